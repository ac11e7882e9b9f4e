"""``garmentfw keypoints dataset RUNS... OUT``: a keypoint dataset from recorded runs."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``keypoints`` subcommand and its ``dataset`` action."""
    parser = subparsers.add_parser("keypoints", help="keypoint datasets from recorded runs")
    actions = parser.add_subparsers(dest="action", required=True, metavar="ACTION")
    dataset = actions.add_parser(
        "dataset", help="label the flattened observations of recorded runs with their keypoints",
        description="Every recorded observation with coverage above --min-coverage, labelled with "
        "its privileged keypoints (named by side, in pixels): OUT/<category>.npz (rgb, mask, "
        "keypoints_px, names, episode_ids, step_index, coverage; NumPy alone loads it) and "
        "OUT/meta.json.")
    dataset.add_argument("runs", nargs="+", metavar="RUN", help="MCAP run directories or files")
    dataset.add_argument("out", metavar="OUT", help="folder to write")
    dataset.add_argument("--min-coverage", type=float, default=0.8,
                         help="keep observations above this coverage (the paper: 0.8)")
    dataset.set_defaults(func=_dataset)


def _dataset(args: argparse.Namespace) -> int:
    from garmentfw.keypoints import build_keypoint_dataset

    counts = build_keypoint_dataset(args.runs, args.out, min_coverage=args.min_coverage)
    for category, n in counts.items():
        print(f"{args.out}/{category}.npz: {n} images")
    return 0
