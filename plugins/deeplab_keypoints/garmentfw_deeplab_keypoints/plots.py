"""Pictures of trained detectors: held-out detections beside their labels, and the loss curve.

``python -m garmentfw_deeplab_keypoints.plots CHECKPOINT DATASET.npz... OUT.png``: a row per
dataset (one category each): ``--images`` held-out images (the training split's held-out
episodes) with each label as a circle and its detection as a cross of the same colour, and
the training loss over the epochs of the checkpoint's ``train_log.jsonl``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from garmentfw.errors import GarmentfwError
from garmentfw.keypoints import load_keypoint_dataset
from garmentfw.learning.plots import read_log, save_figure

__all__ = ["plot_detectors"]


def plot_detectors(checkpoint: str, datasets: Sequence[str | Path], out: str | Path, *,
                   images: int = 4, holdout_every: int = 5) -> Path:
    """Write the figure (PNG) at ``out``; returns its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from garmentfw.valuemaps import checkpoint_path
    from garmentfw_deeplab_keypoints.configuration import DeepLabKeypointsConfig
    from garmentfw_deeplab_keypoints.detector import SHIPPED, DeepLabKeypointDetector, masked_rgb_array
    from garmentfw_deeplab_keypoints.heatmaps import heatmap_peaks
    from garmentfw_deeplab_keypoints.train import split_by_episode

    detector = DeepLabKeypointDetector(DeepLabKeypointsConfig(checkpoint=checkpoint))
    fig, axes = plt.subplots(len(datasets), images + 1, figsize=(2.4 * (images + 1.6), 2.5 * len(datasets)),
                             squeeze=False, gridspec_kw={"width_ratios": [1] * images + [1.6]})
    colours = plt.get_cmap("tab10")
    for row, path in zip(axes, datasets, strict=True):
        data = load_keypoint_dataset(path)
        _, held = split_by_episode(data.episode_ids, holdout_every)
        chosen = held[np.linspace(0, len(held) - 1, images).astype(int)]
        rgb = masked_rgb_array(data.rgb[chosen], data.mask[chosen])
        maps = detector.trainer(data.category).heatmaps(rgb)
        for ax, image, heat, labels in zip(row, data.rgb[chosen], maps, data.keypoints_px[chosen],
                                           strict=False):
            peaks, _ = heatmap_peaks(heat)
            ax.imshow(image)
            for k in range(len(data.names)):
                ax.plot(labels[k, 1], labels[k, 0], "o", mfc="none", mec=colours(k), ms=7)
                ax.plot(peaks[k, 1], peaks[k, 0], "x", color=colours(k), ms=7)
            ax.set_xlim(-0.5, image.shape[1] - 0.5), ax.set_ylim(image.shape[0] - 0.5, -0.5)
            ax.set_xticks([]), ax.set_yticks([])
        row[0].set_ylabel(data.category.value)
        log = read_log(checkpoint_path(checkpoint, SHIPPED) / data.category.value)
        epochs = [r["epoch"] for r in log]
        curve = row[-1]
        curve.plot(epochs, [r["loss"] for r in log], color="tab:red")
        curve.set_yscale("log"), curve.set_xlabel("epoch"), curve.set_ylabel("training loss (BCE)")
    axes[0][0].set_title("o label, x detection", fontsize=9)
    return save_figure(fig, out)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("checkpoint", help="a checkpoint folder (one sub-folder per category) or cpu")
    parser.add_argument("datasets", nargs="+", help="<category>.npz files, then OUT.png")
    parser.add_argument("--images", type=int, default=4, help="held-out images per category")
    parser.add_argument("--holdout-every", type=int, default=5)
    args = parser.parse_args(argv)
    *datasets, out = args.datasets
    if not datasets:
        parser.error("give at least one DATASET.npz and OUT.png")
    try:
        print(plot_detectors(args.checkpoint, datasets, out, images=args.images,
                             holdout_every=args.holdout_every))
    except (GarmentfwError, FileNotFoundError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
