"""The reproduction report: the paper's tables and figures from finished runs (docs/report.md).

``garmentfw report RUNS... --out DIR`` (:func:`build_report`); ``garmentfw results`` prints one
Markdown table of the same numbers (:func:`results_table`). Names load on first access.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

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
