"""``garmentfw results NAME=RUN_DIR ...``: the Markdown result table of finished evaluation runs."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``results`` subcommand."""
    parser = subparsers.add_parser(
        "results", help="Markdown table of finished eval runs (coverage, IoU, kd, R_CIK, 95 %% CIs)",
        description="One row per NAME=RUN_DIR of a finished garmentfw eval run: final-step means "
        "with 95 % intervals of coverage, IoU, kd and R_CIK (alpha 0.2, beta 0.4), and the share "
        "of flings. --paper adds the paper's numbers of rows named apsnet, apsnet_no_kpr, "
        "apsnet_no_aom, apsnet_no_iou, pp, sfling, flingbot, cloth_funnels, apsnet_pants, "
        "apsnet_skirt and the Table 3 cells a02_b02 ... a06_b02. garmentfw report builds the "
        "whole page (every table, Figure 6, provenance).",
    )
    parser.add_argument("runs", nargs="+", metavar="NAME=RUN_DIR")
    parser.add_argument("--paper", action="store_true", help="add the paper's numbers")
    parser.set_defaults(func=_results)


def _results(args: argparse.Namespace) -> int:
    from garmentfw.report import results_table

    print(results_table(args.runs, paper=args.paper))
    return 0
