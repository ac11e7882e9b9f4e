"""``garmentfw fold-eval NAME=RUN_DIR ...``: fold success of finished, recorded runs."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``fold-eval`` subcommand."""
    parser = subparsers.add_parser(
        "fold-eval", help="fold success of recorded runs against each task's folded target",
        description="For every recorded episode of each NAME=RUN_DIR: the task's target folded "
        "state (the canonical flat garment folded by the run's folder with privileged keypoints) "
        "and the mean particle distance of the episode's final state to it; success below "
        "0.03 m. Prints a Markdown row per run (success rate with its 95 % Wilson interval).")
    parser.add_argument("runs", nargs="+", metavar="NAME=RUN_DIR")
    parser.set_defaults(func=_fold_eval)


def _fold_eval(args: argparse.Namespace) -> int:
    from garmentfw.folding.evaluation import evaluate_folds, fold_table

    print(fold_table(evaluate_folds(args.runs)))
    return 0
