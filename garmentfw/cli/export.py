"""``garmentfw export lerobot RUN_DIR_OR_FILES... OUT_ROOT --repo-id NAME``."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from garmentfw.validation import check_output_dir


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``export`` subcommand."""
    parser = subparsers.add_parser(
        "export", help="export recorded episodes (MCAP) to a dataset format",
        description="Export recorded episodes to a dataset format.",
    )
    formats = parser.add_subparsers(dest="format", metavar="FORMAT", required=True)
    lerobot = formats.add_parser(
        "lerobot", help="a LeRobot v3 dataset at OUT_ROOT/REPO_ID",
        description="Write a LeRobot v3 dataset at OUT_ROOT/REPO_ID from a run directory "
        "(its episodes/*.mcap), folders of .mcap files, or episode files. The dataset appears "
        "only when the export succeeded.",
    )
    lerobot.add_argument("sources", nargs="+", type=Path, metavar="RUN_DIR_OR_FILES")
    lerobot.add_argument("out_root", type=Path, metavar="OUT_ROOT")
    lerobot.add_argument("--repo-id", required=True, help="dataset id, user/name")
    lerobot.add_argument("--fps", type=int, default=1, help="dataset frame rate, Hz (default 1)")
    lerobot.add_argument("--videos", action="store_true",
                         help="store the top camera as AV1 video instead of PNG images")
    lerobot.add_argument("--dense", action="store_true",
                         help="add each primitive's dense frames (those with an image)")
    lerobot.add_argument("--success-coverage", type=float, default=0.9,
                         help="coverage at which next.success is true when metrics lack "
                         "'success' (default 0.9)")
    lerobot.set_defaults(func=_run_lerobot)


def _run_lerobot(args: argparse.Namespace) -> int:
    check_output_dir(args.out_root / args.repo_id, what="the dataset folder OUT_ROOT/REPO_ID",
                     hint="choose another OUT_ROOT")  # before anything is read or written
    from garmentfw.export import export_lerobot

    _quiet_progress_bars()
    started = time.perf_counter()
    done = export_lerobot(args.sources, args.out_root, args.repo_id, fps=args.fps,
                          use_videos=args.videos, dense=args.dense,
                          success_coverage=args.success_coverage)
    print(f"wrote {done.episodes} episodes, {done.frames} frames to {done.root} "
          f"in {time.perf_counter() - started:.1f} s")
    return 0


def _quiet_progress_bars() -> None:
    try:
        import datasets

        datasets.disable_progress_bars()  # type: ignore[attr-defined]
    except ImportError:  # lerobot reports the missing extra itself
        pass
