"""Build (or verify) the stored held-out test sets: ``python -m garmentfw_sapien_cloth.solver.testsets``.

Each category's 50 test tasks are generated from their seeds (:func:`garmentfw.tasks.make_task`),
crumpled by the solver and written to ``datasets/<category>_test_<difficulty>.npz`` with their
SHA-256 in ``datasets/checksums.json``. ``--verify K`` regenerates the first K tasks of each
stored set and reports the largest particle distance to the stored positions.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from garmentfw.garments import TEST_SHAPES
from garmentfw.tasks import dataset_dir, load_task_set, make_task, save_task_set, set_name
from garmentfw.types import Difficulty, Split
from garmentfw_sapien_cloth.solver.crumpling import crumple

__all__ = ["build", "main", "verify"]

CATEGORIES = ("long_sleeve", "pants", "skirt", "tshirt", "towel")


def build(category: str, *, difficulty: Difficulty = Difficulty.HARD,
          count: int = TEST_SHAPES) -> str:
    """Generate, crumple and store one category's test set; returns the file's SHA-256."""
    tasks = [make_task(category, Split.TEST, i, difficulty=difficulty) for i in range(count)]
    positions = [crumple(t) for t in tasks]
    return save_task_set(dataset_dir() / set_name(category, Split.TEST, difficulty), tasks,
                         positions, list(range(count)))


def verify(category: str, *, difficulty: Difficulty = Difficulty.HARD, count: int = 2) -> float:
    """Largest distance (m) between regenerated and stored positions of the first tasks."""
    stored = load_task_set(dataset_dir() / set_name(category, Split.TEST, difficulty))
    worst = 0.0
    for task in stored[:count]:
        fresh = crumple(make_task(category, Split.TEST, int(task.task_id.rsplit("/", 1)[1]),
                                  difficulty=difficulty))
        worst = max(worst, float(np.linalg.norm(fresh - task.initial_positions, axis=1).max()))
    return worst


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("categories", nargs="*", default=list(CATEGORIES))
    parser.add_argument("--difficulty", choices=[d.value for d in Difficulty],
                        default=Difficulty.HARD.value)
    parser.add_argument("--verify", type=int, default=0, metavar="K",
                        help="regenerate K tasks per stored set and compare instead of building")
    args = parser.parse_args(argv)
    difficulty = Difficulty(args.difficulty)
    for category in args.categories:
        t0 = time.perf_counter()
        if args.verify:
            worst = verify(category, difficulty=difficulty, count=args.verify)
            print(f"{category}: max distance regenerated vs stored {worst * 1e3:.3f} mm")
        else:
            digest = build(category, difficulty=difficulty)
            print(f"{category}: {digest[:16]}... in {time.perf_counter() - t0:.0f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
