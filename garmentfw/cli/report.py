"""``garmentfw report RUNS... --out DIR``: the reproduction report of finished runs (docs/report.md)."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``report`` subcommand."""
    parser = subparsers.add_parser(
        "report", help="HTML page (and Markdown / CSV tables) of the paper's tables from finished runs",
        description="Build the reproduction report from finished run directories (nothing is re-run): "
        "Tables 1-4 beside the paper's numbers with every row's training budget, Figure 6 "
        "(coverage and IoU against step), the median episode of each method, folding success per "
        "category and the provenance of every row. Each RUN is NAME=RUN_DIR (NAME a row: apsnet, "
        "pp, sfling, flingbot, cloth_funnels, random, scripted, apsnet_no_kpr, apsnet_no_aom, "
        "apsnet_no_iou, apsnet_pants, apsnet_skirt, a02_b02, a02_b04, a04_b02, a04_b04, a06_b02, "
        "fold_<long_sleeve|pants|skirt>_<gt_flat|detected_flat|pipeline|pipeline_gt>), a RUN_DIR "
        "(its row read from its config.yaml) or a sweep directory of garmentfw run -m (every run "
        "in it, rows read from their configs). The first run given for a row fills it.",
    )
    parser.add_argument("runs", nargs="+", metavar="RUN", help="NAME=RUN_DIR, RUN_DIR or SWEEP_DIR")
    parser.add_argument("--out", required=True, help="report folder (new, empty, or an earlier report)")
    parser.add_argument("--allow-missing", action="store_true",
                        help="a NAME=RUN_DIR whose run is missing or unfinished is a 'not run' row, not an error")
    parser.add_argument("--fold-targets", choices=("recorded", "simulate"), default="recorded",
                        help="fold targets from each category's gt_flat run (default; no simulation) or "
                        "computed anew by the simulator, as garmentfw fold-eval does")
    parser.add_argument("--no-strips", action="store_true", help="skip the episode strips (faster)")
    parser.set_defaults(func=_report)


def _report(args: argparse.Namespace) -> int:
    from garmentfw.report import build_report

    out = build_report(args.runs, args.out, allow_missing=args.allow_missing,
                       fold_targets=args.fold_targets, strips=not args.no_strips)
    print(f"report: {out / 'index.html'} (tables: {out / 'tables.md'})")
    return 0
