"""Measure a detector checkpoint on the held-out split of keypoint datasets.

``python -m garmentfw_deeplab_keypoints.measure CHECKPOINT DATASET.npz... [--holdout-every 5]``
prints, per dataset (one category each), a Markdown row per keypoint: its mean pixel error on
the held-out images (the same split as training, :func:`.train.split_by_episode`) and the
share within :data:`.train.WITHIN_PX`, then the category's mean; ``--json`` prints the numbers.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from garmentfw.errors import GarmentfwError
from garmentfw.keypoints import load_keypoint_dataset

__all__ = ["measure"]


def measure(checkpoint: str, dataset: str, *, holdout_every: int = 5) -> dict[str, Any]:
    """Held-out errors of ``checkpoint``'s network for the dataset's category (px)."""
    import numpy as np

    from garmentfw_deeplab_keypoints.configuration import DeepLabKeypointsConfig
    from garmentfw_deeplab_keypoints.detector import DeepLabKeypointDetector
    from garmentfw_deeplab_keypoints.train import WITHIN_PX, errors_px, split_by_episode

    data = load_keypoint_dataset(dataset)
    trainer = DeepLabKeypointDetector(DeepLabKeypointsConfig(checkpoint=checkpoint)).trainer(data.category)
    _, held = split_by_episode(data.episode_ids, holdout_every)
    table = errors_px(trainer, data, held)
    return {"category": data.category.value, "images": len(held),
            "episodes": len(set(str(e) for e in data.episode_ids[held])),
            "error_px": {n: float(v) for n, v in zip(data.names, table.mean(0), strict=True)},
            "within_5px": {n: float(v) for n, v in
                           zip(data.names, (table <= WITHIN_PX).mean(0), strict=True)},
            "mean_error_px": float(table.mean()), "median_error_px": float(np.median(table)),
            "mean_within_5px": float((table <= WITHIN_PX).mean())}


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("checkpoint", help="a checkpoint folder (one sub-folder per category) or cpu")
    parser.add_argument("datasets", nargs="+", help="<category>.npz files of garmentfw keypoints dataset")
    parser.add_argument("--holdout-every", type=int, default=5)
    parser.add_argument("--json", action="store_true", help="print the numbers as JSON")
    args = parser.parse_args(argv)
    try:
        results = [measure(args.checkpoint, d, holdout_every=args.holdout_every) for d in args.datasets]
    except GarmentfwError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(results, indent=2))
        return 0
    print("| category | keypoint | held-out images | mean error (px) | within 5 px |")
    print("|---|---|---|---|---|")
    for r in results:
        for name, px in r["error_px"].items():
            print(f"| {r['category']} | {name} | {r['images']} | {px:.1f} | {r['within_5px'][name]:.2f} |")
        print(f"| {r['category']} | **mean** (median {r['median_error_px']:.1f}) | {r['images']} | "
              f"{r['mean_error_px']:.1f} | {r['mean_within_5px']:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
