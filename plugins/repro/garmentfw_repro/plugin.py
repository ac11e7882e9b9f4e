"""Registration of the reproduction (hook implementations only)."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.report.catalogue import Catalogue


@hookimpl
def garmentfw_report_catalogues() -> dict[str, Catalogue]:
    """``garmentfw report --catalogue apsnet`` (the default while this is the only one)."""
    from garmentfw_repro.catalogue import APSNET

    return {APSNET.name: APSNET}


@hookimpl
def garmentfw_recipe_search_paths() -> list[str]:
    """The ``repro`` group (a row each) and the ``repro_sweep`` recipe of every row."""
    return ["pkg://garmentfw_repro.recipes"]
