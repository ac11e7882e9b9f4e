"""The rows and tables of a report: which run is which row, and any published numbers beside it.

A catalogue says what the page shows. The core's own, :data:`RUNS`, knows no paper: every run
is a row named by the user (``NAME=RUN_DIR``) or by its policy, and one table lists them all.
A package that reproduces a paper registers its catalogue (rows with the paper's numbers, its
tables, how a run's config picks its row) through ``garmentfw_report_catalogues``;
``garmentfw report --catalogue NAME`` picks one, and with exactly one registered it is the default.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from garmentfw.errors import ConfigError

__all__ = [
    "RUNS",
    "Catalogue",
    "PaperNumbers",
    "RowSpec",
    "TableSpec",
    "catalogue_named",
    "catalogues",
]


@dataclass(frozen=True)
class PaperNumbers:
    """A row's published numbers (None: not given there)."""

    coverage_pct: float | None = None
    """Final coverage, %."""
    iou_pct: float | None = None
    """Final IoU with the target mask, %."""
    kd: float | None = None
    """Keypoint distance, in the publication's unit (it may not state one: compare rankings)."""
    r_cik: float | None = None
    """The R_CIK column (dimensionless)."""
    fold: str | None = None
    """Fold success as published (e.g. ``12/15``)."""


@dataclass(frozen=True)
class RowSpec:
    """One row a run can fill."""

    key: str
    """The row's name (``NAME`` in ``NAME=RUN_DIR``)."""
    label: str
    """How the page names the row."""
    paper: PaperNumbers | None = None
    """The published numbers, when there are any."""
    optional: bool = False
    """Shown only when a run fills it (bounds and extra conditions); required rows say "not run"."""


@dataclass(frozen=True)
class TableSpec:
    """One table of the page: its rows, each filled by the first of its keys that has a run."""

    ident: str
    """File-name stem (``table1``) and HTML id."""
    title: str
    caption: str
    rows: tuple[tuple[str, tuple[str, ...]], ...]
    """(row key shown, keys tried in order): ``("a02_b04", ("a02_b04", "apsnet"))``."""
    kind: str = "eval"
    """``eval`` (coverage, IoU, KD, R_CIK) or ``fold`` (fold success)."""


def _policy_name(config: Mapping[str, Any]) -> str | None:
    name = (config.get("policy") or {}).get("name")
    return str(name) if name else None


_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_.-]*$")


@dataclass(frozen=True)
class Catalogue:
    """What a report shows: its rows, its tables and how a run's config picks its row.

    With no ``rows`` every name is a row of its own (labelled by its name), and the tables are
    one evaluation table of every run given, in order (:meth:`tables_for`).
    """

    name: str
    """``--catalogue NAME``."""
    title: str
    """The page's title."""
    summary: str
    """One sentence after the page's build line (what the page compares)."""
    rows: Mapping[str, RowSpec] = field(default_factory=lambda: MappingProxyType({}))
    """Row key -> its spec; empty: any name is a row."""
    tables: tuple[TableSpec, ...] = ()
    """The page's tables, in order; empty: one table of every run."""
    row_of: Callable[[Mapping[str, Any]], str | None] = _policy_name
    """The row a resolved run config fills, or None (the user must name it)."""
    aliases: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    """Other names of rows (``apsnet_cpu`` -> ``apsnet``)."""
    categories: tuple[str, ...] = ()
    """Garment categories of the fold rows (whose targets the report makes per category)."""
    reference_env_steps: int | None = None
    """Environment steps each published method trained for (budgets are shown as a share of it)."""
    figure_table: str = ""
    """The table whose runs the figure and the episode strips show ("" : the first)."""
    figure_title: str = "Coverage and IoU against step"
    """The figure's heading (and its link in the page's navigation)."""
    figure_lines: str = "one line per run (dashed: optional rows)"
    """What the figure's lines are, for its caption."""
    no_figure: str = "No run was given: no figure."
    """The note in the figure's place when none of its rows has a run."""

    def canonical_key(self, name: str) -> str | None:
        """The row key a user's ``NAME`` stands for (``pp_cpu`` -> ``pp``), or None if it is no row."""
        if not self.rows:
            return name if _NAME.match(name) else None
        name = self.aliases.get(name, name)
        if name in self.rows:
            return name
        base = name.removesuffix("_cpu")
        return base if base in self.rows else None

    def row(self, key: str) -> RowSpec:
        """The spec of row ``key`` (a row of its own name when the catalogue lists none)."""
        return self.rows.get(key) or RowSpec(key, key)

    def known(self) -> str:
        """The row names, for messages."""
        return ", ".join(self.rows) if self.rows else "any name (letters, digits, _ . -)"

    def tables_for(self, keys: tuple[str, ...]) -> tuple[TableSpec, ...]:
        """The tables of a page whose runs fill ``keys``, in the order given."""
        if self.tables:
            return self.tables
        return (TableSpec("runs", "Runs", "Final-step means over each run's episodes with 95 % bootstrap "
                          "intervals, one row per run given.", tuple((k, (k,)) for k in keys)),)

    def figure_rows(self, keys: tuple[str, ...]) -> tuple[str, ...]:
        """The row keys the figure and the strips show."""
        tables = self.tables_for(keys)
        table = next((t for t in tables if t.ident == self.figure_table), tables[0])
        return tuple(k for k, _ in table.rows)

    def fold_rows(self) -> frozenset[str]:
        """Every row key of the fold tables."""
        return frozenset(key for table in self.tables if table.kind == "fold" for key, _ in table.rows)


RUNS = Catalogue(name="runs", title="garmentfw report",
                 summary="Every run's own numbers; no published numbers are compared.")
"""The core's catalogue: a row per run, named by the user or by the run's policy."""


def catalogues() -> dict[str, Catalogue]:
    """The core's catalogue and every one that plugins register, by name."""
    from garmentfw.hooks import plugin_manager

    found = {RUNS.name: RUNS}
    for registered in plugin_manager().hook.garmentfw_report_catalogues():
        for catalogue in (registered or {}).values():
            found[catalogue.name] = catalogue
    return found


def catalogue_named(name: str | None = None) -> Catalogue:
    """The catalogue ``name``; None: the one a plugin registers if exactly one does, else :data:`RUNS`.

    Raises:
        ConfigError: No catalogue has that name.

    """
    found = catalogues()
    if name is None:
        registered = [c for key, c in found.items() if key != RUNS.name]
        return registered[0] if len(registered) == 1 else RUNS
    if name not in found:
        raise ConfigError(f"--catalogue {name!r}: known catalogues: {', '.join(sorted(found))} "
                          "(install the package that provides it; `garmentfw plugins` lists them)")
    return found[name]
