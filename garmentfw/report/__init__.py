"""The report of finished runs: tables with intervals, curves, strips, provenance (docs/report.md).

What the page shows comes from a catalogue (:mod:`.catalogue`): the core's is a row per run; a
package that reproduces a paper registers its own (``garmentfw-repro``: APS-Net's Tables 1-4).

``garmentfw report RUNS... --out DIR`` (:func:`build_report`); ``garmentfw results`` prints one
Markdown table of the same numbers (:func:`results_table`). Names load on first access.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.report.build import build_report as build_report
    from garmentfw.report.catalogue import RUNS as RUNS
    from garmentfw.report.catalogue import Catalogue as Catalogue
    from garmentfw.report.catalogue import RowSpec as RowSpec
    from garmentfw.report.catalogue import TableSpec as TableSpec
    from garmentfw.report.catalogue import catalogue_named as catalogue_named
    from garmentfw.report.results import paper_numbers as paper_numbers
    from garmentfw.report.results import results_table as results_table
    from garmentfw.report.runs import RunRecord as RunRecord
    from garmentfw.report.runs import select_runs as select_runs
    from garmentfw.report.stats import EvalStats as EvalStats
    from garmentfw.report.stats import eval_stats as eval_stats
    from garmentfw.report.stats import r_cik as r_cik

_EXPORTS = {
    "build_report": "garmentfw.report.build",
    "RUNS": "garmentfw.report.catalogue",
    "Catalogue": "garmentfw.report.catalogue",
    "RowSpec": "garmentfw.report.catalogue",
    "TableSpec": "garmentfw.report.catalogue",
    "catalogue_named": "garmentfw.report.catalogue",
    "RunRecord": "garmentfw.report.runs",
    "select_runs": "garmentfw.report.runs",
    "EvalStats": "garmentfw.report.stats",
    "eval_stats": "garmentfw.report.stats",
    "r_cik": "garmentfw.report.stats",
    "paper_numbers": "garmentfw.report.results",
    "results_table": "garmentfw.report.results",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
