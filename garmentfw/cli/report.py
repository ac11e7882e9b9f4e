"""``garmentfw report RUNS... --out DIR``: the report of finished runs (docs/report.md)."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``report`` subcommand."""
    parser = subparsers.add_parser(
        "report", help="HTML page (and Markdown / CSV tables) of finished runs",
        description="Build the report from finished run directories (nothing is re-run): tables of "
        "final-step metrics with 95 % intervals and every row's training budget, coverage and IoU "
        "against step, the median episode of each row and the provenance of every row, laid out by "
        "a catalogue: the core's (runs) has a row per run; garmentfw-repro's (apsnet, the default "
        "when installed) has the paper's Tables 1-4 and folding beside its numbers. Each RUN is "
        "NAME=RUN_DIR (NAME a row of the catalogue), a RUN_DIR (its row read from its config.yaml) or "
        "a sweep directory of garmentfw run -m (every run in it, rows read from their configs). The "
        "first run given for a row fills it.",
    )
    parser.add_argument("runs", nargs="+", metavar="RUN", help="NAME=RUN_DIR, RUN_DIR or SWEEP_DIR")
    parser.add_argument("--out", required=True, help="report folder (new, empty, or an earlier report)")
    parser.add_argument("--allow-missing", action="store_true",
                        help="a NAME=RUN_DIR whose run is missing or unfinished is a 'not run' row, not an error")
    parser.add_argument("--fold-targets", choices=("recorded", "simulate"), default="recorded",
                        help="fold targets from each category's gt_flat run (default; no simulation) or "
                        "computed anew by the simulator, as garmentfw fold-eval does")
    parser.add_argument("--no-strips", action="store_true", help="skip the episode strips (faster)")
    parser.add_argument("--catalogue", default=None,
                        help="which rows and tables (runs: a row per run; a plugin's, e.g. apsnet; "
                        "default: the plugin's when one is installed, else runs)")
    parser.set_defaults(func=_report)


def _report(args: argparse.Namespace) -> int:
    from garmentfw.report import build_report

    out = build_report(args.runs, args.out, allow_missing=args.allow_missing,
                       fold_targets=args.fold_targets, strips=not args.no_strips, catalogue=args.catalogue)
    print(f"report: {out / 'index.html'} (tables: {out / 'tables.md'})")
    return 0
