"""The paper's report catalogue: its rows and tables (:mod:`.rows`) and the rule that reads a run's row (:mod:`.classify`)."""

from __future__ import annotations

from types import MappingProxyType

from garmentfw.report.catalogue import Catalogue
from garmentfw_repro.classify import row_of
from garmentfw_repro.rows import CATEGORIES, PAPER_ENV_STEPS, ROWS, TABLES

__all__ = ["APSNET"]


def _apsnet() -> Catalogue:
    return Catalogue(
        name="apsnet", title="APS-Net reproduction report",
        summary="Ours beside the paper's numbers (ICML 2025, simulation); the training budget of every "
                "row is stated.",
        rows=MappingProxyType(ROWS), tables=TABLES, row_of=row_of,
        aliases=MappingProxyType({"apsnet_cpu": "apsnet"}), categories=CATEGORIES,
        reference_env_steps=PAPER_ENV_STEPS, figure_table="table1",
        figure_title="Figure 6: coverage and IoU against step",
        figure_lines="one line per method of Table 1 (dashed: the bounds)",
        no_figure="No run of a Table 1 method was given: no Figure 6.")


APSNET = _apsnet()
"""The paper's catalogue (``garmentfw report --catalogue apsnet``, the default with this package)."""
