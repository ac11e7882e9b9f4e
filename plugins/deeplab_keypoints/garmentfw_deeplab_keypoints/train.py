"""Train one category's detector on a keypoint dataset, and measure it on a held-out split.

``python -m garmentfw_deeplab_keypoints.train DATASET.npz OUT [--epochs N] [--preset cpu]``:

- **Split** by episode: every ``holdout_every``-th episode (in sorted id order) is held out, so
  no held-out image shares an episode with a training one.
- **Epochs**: the training images shuffled (seeded), batches of ``batch_size``, each image
  rotated and scaled (:mod:`.augmentation`); the held-out images without augmentation.
- **Log**: ``OUT/train_log.jsonl``, one row per epoch: the mean training loss, and on the
  held-out split the mean pixel error of each keypoint and the share within 5 px.
- **Checkpoint**: ``OUT/checkpoints/final/<category>/`` (weights and Adam state, the
  :func:`garmentfw.learning.save_checkpoint` format); ``keypoints.checkpoint=OUT/checkpoints/final``
  loads it into the detector.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from garmentfw.keypoints import KeypointDataset, load_keypoint_dataset
from garmentfw_deeplab_keypoints.configuration import KEYPOINTS, DeepLabKeypointsConfig
from garmentfw_deeplab_keypoints.detector import masked_rgb_array
from garmentfw_deeplab_keypoints.heatmaps import heatmap_peaks
from garmentfw_deeplab_keypoints.trainer import KeypointTrainer

__all__ = ["WITHIN_PX", "evaluate", "split_by_episode", "train_keypoints"]

WITHIN_PX = 5.0
"""A detection this close to its label (pixels) counts as correct."""


def split_by_episode(episode_ids: np.ndarray, holdout_every: int) -> tuple[np.ndarray, np.ndarray]:
    """(train, held-out) image indices; every ``holdout_every``-th episode is held out."""
    episodes = sorted(set(str(e) for e in episode_ids))
    held = {e for i, e in enumerate(episodes) if i % holdout_every == holdout_every - 1}
    mask = np.array([str(e) in held for e in episode_ids])
    return np.flatnonzero(~mask), np.flatnonzero(mask)


def evaluate(trainer: KeypointTrainer, data: KeypointDataset, indices: np.ndarray, *,
             batch: int = 32) -> dict[str, Any]:
    """Mean pixel error per keypoint and the share of detections within :data:`WITHIN_PX`."""
    errors = []
    for start in range(0, len(indices), batch):
        chosen = indices[start:start + batch]
        maps = trainer.heatmaps(masked_rgb_array(data.rgb[chosen], data.mask[chosen]))
        for heat, labels in zip(maps, data.keypoints_px[chosen], strict=True):
            peaks, _ = heatmap_peaks(heat)
            errors.append(np.linalg.norm(peaks - labels, axis=1))
    table = np.array(errors).reshape(-1, len(data.names))
    return {"images": len(table),
            "error_px": {n: float(v) for n, v in zip(data.names, table.mean(0), strict=True)},
            "mean_error_px": float(table.mean()) if table.size else float("nan"),
            "within_5px": float((table <= WITHIN_PX).mean()) if table.size else float("nan")}


def train_keypoints(dataset: str | Path, out: str | Path, config: DeepLabKeypointsConfig, *,
                    holdout_every: int = 5, seed: int = 0) -> dict[str, Any]:
    """Train, log each epoch, save the final checkpoint; returns the last held-out evaluation."""
    from garmentfw.learning import LearnerState, save_checkpoint

    data = load_keypoint_dataset(dataset)
    if data.names != KEYPOINTS.get(data.category):
        raise ValueError(f"{dataset}: keypoints {data.names} are not the detector's "
                         f"{KEYPOINTS.get(data.category)}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    train_idx, held_idx = split_by_episode(data.episode_ids, holdout_every)
    trainer = KeypointTrainer(config, data.category)
    rng = np.random.default_rng(seed)
    images = masked_rgb_array(data.rgb, data.mask)
    result: dict[str, Any] = {}
    with (out / "train_log.jsonl").open("w") as log:
        for epoch in tqdm(range(config.epochs), desc=f"keypoints {data.category.value}",
                          unit="epoch", disable=None):
            order = rng.permutation(train_idx)
            losses = [trainer.update(images[chosen], data.keypoints_px[chosen], rng)["loss"]
                      for chosen in np.array_split(order, max(1, len(order) // config.batch_size))]
            result = evaluate(trainer, data, held_idx) if len(held_idx) else {}
            log.write(json.dumps({"epoch": epoch + 1, "loss": float(np.mean(losses)),
                                  "train_images": len(train_idx), **result}) + "\n")
            log.flush()
    state = LearnerState(weights=trainer.network.state_dict(),
                         optimizer=trainer.optimizer.state_dict())
    save_checkpoint(out / "checkpoints" / "final" / data.category.value, state,
                    step=config.epochs, overwrite=True,
                    config={"dataset": str(dataset), "category": data.category.value,
                            "epochs": config.epochs, "preset": config.preset, "seed": seed,
                            "holdout_every": holdout_every})
    return result


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset", help="a <category>.npz of garmentfw keypoints dataset")
    parser.add_argument("out", help="folder for train_log.jsonl and checkpoints/")
    parser.add_argument("--epochs", type=int, default=200, help="passes over the training split")
    parser.add_argument("--preset", default="cpu", help="cpu or paper")
    parser.add_argument("--batch-size", type=int, default=32)
    parser.add_argument("--holdout-every", type=int, default=5)
    args = parser.parse_args(argv)
    config = DeepLabKeypointsConfig(preset=args.preset, epochs=args.epochs,
                                    batch_size=args.batch_size)
    print(json.dumps(train_keypoints(args.dataset, args.out, config,
                                     holdout_every=args.holdout_every)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
