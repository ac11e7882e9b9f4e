"""The reproduction report: the paper's tables and figures from finished runs (docs/report.md).

``garmentfw report RUNS... --out DIR`` (:func:`build_report`); ``garmentfw results`` prints one
Markdown table of the same numbers (:func:`results_table`). Names load on first access.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.report.build import build_report as build_report
    from garmentfw.report.catalogue import ROWS as ROWS
    from garmentfw.report.catalogue import TABLES as TABLES
    from garmentfw.report.catalogue import RowSpec as RowSpec
    from garmentfw.report.classify import row_of as row_of
    from garmentfw.report.results import PAPER as PAPER
    from garmentfw.report.results import results_table as results_table
    from garmentfw.report.runs import RunRecord as RunRecord
    from garmentfw.report.runs import select_runs as select_runs
    from garmentfw.report.stats import EvalStats as EvalStats
    from garmentfw.report.stats import eval_stats as eval_stats
    from garmentfw.report.stats import r_cik as r_cik

_EXPORTS = {
    "build_report": "garmentfw.report.build",
    "ROWS": "garmentfw.report.catalogue",
    "TABLES": "garmentfw.report.catalogue",
    "RowSpec": "garmentfw.report.catalogue",
    "row_of": "garmentfw.report.classify",
    "RunRecord": "garmentfw.report.runs",
    "select_runs": "garmentfw.report.runs",
    "EvalStats": "garmentfw.report.stats",
    "eval_stats": "garmentfw.report.stats",
    "r_cik": "garmentfw.report.stats",
    "PAPER": "garmentfw.report.results",
    "results_table": "garmentfw.report.results",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
