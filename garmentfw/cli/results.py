"""``garmentfw results NAME=RUN_DIR ...``: the Markdown result table of finished evaluation runs."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``results`` subcommand."""
    parser = subparsers.add_parser(
        "results", help="Markdown table of finished eval runs (coverage, IoU, kd, R_CIK, 95 %% CIs)",
        description="One row per NAME=RUN_DIR of a finished garmentfw eval run: final-step means "
        "with 95 % intervals of coverage, IoU, kd and R_CIK (alpha 0.2, beta 0.4), and the share "
        "of flings. --paper adds the published numbers of rows the report catalogue names "
        "(with garmentfw-repro: the paper's Tables 1-4 rows, e.g. apsnet, sfling, flingbot). "
        "garmentfw report builds the whole page (every table, curves, provenance).",
    )
    parser.add_argument("runs", nargs="+", metavar="NAME=RUN_DIR")
    parser.add_argument("--paper", action="store_true", help="add the published numbers")
    parser.add_argument("--catalogue", default=None, help="whose numbers (default: the installed plugin's)")
    parser.set_defaults(func=_results)


def _results(args: argparse.Namespace) -> int:
    from garmentfw.report import results_table

    print(results_table(args.runs, paper=args.paper, catalogue=args.catalogue))
    return 0
