"""Make a trained run's detectors a shippable checkpoint: half-precision weights and the log.

``python -m garmentfw_deeplab_keypoints.ship RUN DEST``: for every category folder in
``RUN/checkpoints/final/``, the weights alone (no Adam state, no generators), floating tensors
stored as float16 (a MobileNetV3 DeepLabv3 is 44 MB in float32, 22 MB so), and the run's
``train_log.jsonl``, written to ``DEST/<category>/``. ``keypoints.checkpoint=DEST`` loads
it; the network casts the weights back to float32 on loading.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from garmentfw.errors import CheckpointError, GarmentfwError
from garmentfw.learning import LearnerState, load_checkpoint, save_checkpoint

__all__ = ["ship_run"]


def ship_run(run: str | Path, dest: str | Path) -> list[Path]:
    """Write ``dest/<category>/`` for each final checkpoint of ``run``; returns the folders.

    Args:
        run: A training folder of :mod:`garmentfw_deeplab_keypoints.train`.
        dest: The shipped checkpoint folder (replaced category by category).

    Raises:
        CheckpointError: ``run`` has no final checkpoint, or one is incomplete or corrupt.

    """
    finals = sorted(p for p in (Path(run) / "checkpoints" / "final").glob("*")
                    if (p / "checkpoint.json").is_file())
    if not finals:
        raise CheckpointError(f"{run} has no checkpoints/final/<category>/; train it to the end first")
    log_path = Path(run) / "train_log.jsonl"
    written = []
    for final in finals:
        saved = load_checkpoint(final, load_buffer=False)
        weights = {name: t.half() if t.is_floating_point() else t
                   for name, t in saved.learner.weights.items()}
        target = save_checkpoint(Path(dest) / final.name, LearnerState(weights=weights, optimizer={}),
                                 step=saved.step, config={**saved.config, "weights_dtype": "float16"},
                                 overwrite=True)
        if log_path.is_file():
            shutil.copyfile(log_path, target / "train_log.jsonl")
        written.append(target)
    return written


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", help="a training folder (OUT of garmentfw_deeplab_keypoints.train)")
    parser.add_argument("dest", help="the shipped checkpoint folder, e.g. .../checkpoints/cpu")
    args = parser.parse_args(argv)
    try:
        for folder in ship_run(args.run, args.dest):
            print(folder)
    except GarmentfwError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
