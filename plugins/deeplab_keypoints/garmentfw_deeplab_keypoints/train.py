"""Train one category's detector on a keypoint dataset, and measure it on a held-out split.

``python -m garmentfw_deeplab_keypoints.train DATASET.npz OUT [--epochs N] [--preset cpu]``:

- **Split** by episode: every ``holdout_every``-th episode (in sorted id order) is held out, so
  no held-out image shares an episode with a training one.
- **Epochs**: the training images shuffled (seeded), batches of ``batch_size``, each image
  rotated and scaled (:mod:`.augmentation`); the held-out images without augmentation.
- **Log**: ``OUT/train_log.jsonl``, one row per epoch: the mean training loss, and on the
  held-out split the mean pixel error of each keypoint and the share within 5 px.
- **Checkpoints**: ``OUT/checkpoints/latest/<category>/`` every ``checkpoint_every`` epochs
  (weights, Adam state and both generators, the :func:`garmentfw.learning.save_checkpoint`
  format) and ``OUT/checkpoints/final/<category>/`` at the end;
  ``keypoints.checkpoint=OUT/checkpoints/final`` loads it into the detector. ``--resume``
  continues a stopped run from its latest checkpoint, its log cut back to that epoch, exactly
  as if it had not stopped; without it an ``OUT`` that holds a log is refused.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import torch
from tqdm import tqdm

from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.keypoints import KeypointDataset, load_keypoint_dataset
from garmentfw_deeplab_keypoints.configuration import KEYPOINTS, DeepLabKeypointsConfig
from garmentfw_deeplab_keypoints.detector import masked_rgb_array
from garmentfw_deeplab_keypoints.heatmaps import heatmap_peaks
from garmentfw_deeplab_keypoints.trainer import KeypointTrainer

__all__ = ["WITHIN_PX", "errors_px", "evaluate", "split_by_episode", "train_keypoints"]

WITHIN_PX = 5.0
"""A detection this close to its label (pixels) counts as correct."""


def split_by_episode(episode_ids: np.ndarray, holdout_every: int) -> tuple[np.ndarray, np.ndarray]:
    """(train, held-out) image indices; every ``holdout_every``-th episode is held out."""
    episodes = sorted(set(str(e) for e in episode_ids))
    held = {e for i, e in enumerate(episodes) if i % holdout_every == holdout_every - 1}
    mask = np.array([str(e) in held for e in episode_ids])
    return np.flatnonzero(~mask), np.flatnonzero(mask)


def errors_px(trainer: KeypointTrainer, data: KeypointDataset, indices: np.ndarray, *,
              batch: int = 32) -> np.ndarray:
    """(N, K) pixel distance of each detected peak to its label, for the images ``indices``."""
    rows = []
    for start in range(0, len(indices), batch):
        chosen = indices[start:start + batch]
        maps = trainer.heatmaps(masked_rgb_array(data.rgb[chosen], data.mask[chosen]))
        for heat, labels in zip(maps, data.keypoints_px[chosen], strict=True):
            rows.append(np.linalg.norm(heatmap_peaks(heat)[0] - labels, axis=1))
    return np.array(rows).reshape(-1, len(data.names))


def evaluate(trainer: KeypointTrainer, data: KeypointDataset, indices: np.ndarray, *,
             batch: int = 32) -> dict[str, Any]:
    """Mean pixel error per keypoint and the share of detections within :data:`WITHIN_PX`."""
    table = errors_px(trainer, data, indices, batch=batch)
    return {"images": len(table),
            "error_px": {n: float(v) for n, v in zip(data.names, table.mean(0), strict=True)},
            "mean_error_px": float(table.mean()) if table.size else float("nan"),
            "within_5px": float((table <= WITHIN_PX).mean()) if table.size else float("nan")}


def train_keypoints(dataset: str | Path, out: str | Path, config: DeepLabKeypointsConfig, *,
                    holdout_every: int = 5, seed: int = 0, checkpoint_every: int = 10,
                    resume: bool = False) -> dict[str, Any]:
    """Train, log each epoch, save the checkpoints; returns the last held-out evaluation.

    Raises:
        ConfigError: ``out`` holds a training log and ``resume`` is off, or the dataset's
            keypoints are not the detector's.

    """
    data = load_keypoint_dataset(dataset)
    if data.names != KEYPOINTS.get(data.category):
        raise ConfigError(f"{dataset}: keypoints {data.names} are not the detector's "
                          f"{KEYPOINTS.get(data.category)}")
    out = Path(out)
    if (out / "train_log.jsonl").exists() and not resume:
        raise ConfigError(f"{out} already holds a training log; pass --resume to continue it or "
                          "give another OUT")
    out.mkdir(parents=True, exist_ok=True)
    train_idx, held_idx = split_by_episode(data.episode_ids, holdout_every)
    trainer = KeypointTrainer(config, data.category)
    with torch.random.fork_rng(devices=[]):  # dropout draws from torch's global generator
        torch.manual_seed(seed)
        return _train(data, trainer, out, config, train_idx, held_idx, seed=seed, meta={
            "dataset": str(dataset), "category": data.category.value, "epochs": config.epochs,
            "preset": config.preset, "seed": seed, "holdout_every": holdout_every,
            "learning_rate": config.learning_rate, "batch_size": config.batch_size,
            "learning_rate_drops": list(config.learning_rate_drops),
            "sigma_px": config.sigma_px},
            checkpoint_every=checkpoint_every, resume=resume)


def _train(data: KeypointDataset, trainer: KeypointTrainer, out: Path,
           config: DeepLabKeypointsConfig, train_idx: np.ndarray, held_idx: np.ndarray, *,
           seed: int, meta: dict[str, Any], checkpoint_every: int, resume: bool) -> dict[str, Any]:
    from garmentfw.learning import load_checkpoint, save_checkpoint

    log_path, latest = out / "train_log.jsonl", out / "checkpoints" / "latest" / data.category.value
    rng, start, rows = np.random.default_rng(seed), 0, []
    if resume and (latest / "checkpoint.json").is_file():
        saved = load_checkpoint(latest, load_buffer=False)
        trainer.load_state(saved.learner)
        rng, start = saved.numpy_rng(), saved.step
        if saved.torch_rng_state is not None:
            torch.default_generator.set_state(saved.torch_rng_state)
        rows = [json.loads(line) for line in log_path.read_text().splitlines() if line.strip()]
        rows = [r for r in rows if r["epoch"] <= start]

    def save(folder: Path, epoch: int) -> None:
        save_checkpoint(folder, trainer.state(), step=epoch, config=meta, rng=rng,
                        torch_rng=torch.default_generator, overwrite=True)

    images = masked_rgb_array(data.rgb, data.mask)
    result: dict[str, Any] = rows[-1] if rows else {}
    with log_path.open("w") as log:
        log.writelines(json.dumps(r) + "\n" for r in rows)
        for epoch in tqdm(range(start, config.epochs), desc=f"keypoints {data.category.value}",
                          unit="epoch", initial=start, total=config.epochs, disable=None):
            trainer.start_epoch(epoch)
            order = rng.permutation(train_idx)
            losses = [trainer.update(images[chosen], data.keypoints_px[chosen], rng)["loss"]
                      for chosen in np.array_split(order, max(1, len(order) // config.batch_size))]
            trainer.calibrate(images[train_idx])
            result = evaluate(trainer, data, held_idx) if len(held_idx) else {}
            log.write(json.dumps({"epoch": epoch + 1, "loss": float(np.mean(losses)),
                                  "train_images": len(train_idx), **result}) + "\n")
            log.flush()
            if (epoch + 1) % checkpoint_every == 0 or epoch + 1 == config.epochs:
                save(latest, epoch + 1)
    save(out / "checkpoints" / "final" / data.category.value, config.epochs)
    return {k: v for k, v in result.items() if k not in ("epoch", "loss", "train_images")}


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset", help="a <category>.npz of garmentfw keypoints dataset")
    parser.add_argument("out", help="folder for train_log.jsonl and checkpoints/")
    parser.add_argument("--epochs", type=int, default=200, help="passes over the training split")
    parser.add_argument("--preset", default="cpu", help="cpu or paper")
    parser.add_argument("--batch-size", type=int, default=32)
    parser.add_argument("--learning-rate", type=float, default=1e-4, help="Adam's (the paper: 1e-4)")
    parser.add_argument("--lr-drops", type=int, nargs="*", default=[],
                        help="epochs from which the learning rate is a tenth (e.g. 40)")
    parser.add_argument("--sigma-px", type=float, default=2.0, help="heatmap target width, pixels")
    parser.add_argument("--holdout-every", type=int, default=5)
    parser.add_argument("--checkpoint-every", type=int, default=10, help="epochs between checkpoints")
    parser.add_argument("--resume", action="store_true", help="continue OUT from its latest checkpoint")
    args = parser.parse_args(argv)
    try:
        config = DeepLabKeypointsConfig(preset=args.preset, epochs=args.epochs,
                                        batch_size=args.batch_size, sigma_px=args.sigma_px,
                                        learning_rate=args.learning_rate,
                                        learning_rate_drops=tuple(args.lr_drops))
        result = train_keypoints(args.dataset, args.out, config, holdout_every=args.holdout_every,
                                 checkpoint_every=args.checkpoint_every, resume=args.resume)
    except GarmentfwError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
