"""The result table of evaluation runs (``garmentfw results NAME=RUN_DIR ...``).

For each finished run (``garmentfw eval``): its episodes, the final-step mean coverage, IoU and
keypoint distances (by name, ``kd``, and symmetric, ``kd_sym``) with their 95 % intervals, ``R_CIK`` with its interval (:mod:`.stats`) and
the share of flings among its steps. With ``paper=True`` a last column gives the published
numbers of the row's name in the report catalogue (:func:`paper_numbers`; the paper's with
``garmentfw-repro`` installed), coverage and IoU in %, KD in the paper's unstated unit.
``garmentfw report`` builds the whole page from the same numbers.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from garmentfw.errors import ConfigError
from garmentfw.metrics.stats import Interval
from garmentfw.report.catalogue import Catalogue, catalogue_named
from garmentfw.report.stats import eval_stats, r_cik

__all__ = ["paper_numbers", "r_cik", "results_table", "row"]


def paper_numbers(catalogue: Catalogue) -> dict[str, tuple[float, float, float | None]]:
    """Row name -> its published (Cov %, IoU %, KD), for the rows that give coverage and IoU."""
    return {key: (spec.paper.coverage_pct, spec.paper.iou_pct, spec.paper.kd)
            for key, spec in catalogue.rows.items()
            if spec.paper is not None and spec.paper.coverage_pct is not None and spec.paper.iou_pct is not None}


def _paper(name: str, catalogue: Catalogue) -> str:
    key = catalogue.canonical_key(name)
    published = paper_numbers(catalogue)
    if key not in published:
        return ""
    cov, iou, kd = published[key]
    return f"{cov:.1f} / {iou:.1f} / {kd:.3f}" if kd is not None else f"{cov:.1f} / {iou:.1f} / -"


def _cell(value: Interval | None) -> str:
    return f"{value.mean:.3f} [{value.low:.3f}, {value.high:.3f}]" if value is not None else "-"


def row(name: str, run_dir: str | Path, *, paper: bool = False, catalogue: Catalogue | None = None) -> str:
    """One Markdown table row of a run (``paper``: with the catalogue's published numbers)."""
    stats = eval_stats(json.loads((Path(run_dir) / "metrics.json").read_text()))
    cells = [name, str(stats.episodes), _cell(stats.coverage), _cell(stats.iou), _cell(stats.kd_m),
             _cell(stats.kd_sym_m), _cell(stats.r_cik),
             f"{100.0 * stats.fling_share:.0f}" if stats.fling_share is not None else "-"]
    if paper:
        cells.append(_paper(name, catalogue or catalogue_named()))
    return "| " + " | ".join(cells) + " |"


def results_table(runs: Sequence[str], *, paper: bool = False, catalogue: str | None = None) -> str:
    """The Markdown table of ``NAME=RUN_DIR`` items, one row each, in the given order.

    Raises:
        ConfigError: An item is not ``NAME=RUN_DIR`` of a finished evaluation run.

    """
    layout = catalogue_named(catalogue) if paper else None
    rows = []
    for item in runs:
        name, _, path = item.partition("=")
        if not name or not (Path(path) / "metrics.json").is_file():
            raise ConfigError(f"{item!r}: {path!r} has no metrics.json; give NAME=RUN_DIR of a "
                              "finished garmentfw eval run (NAME without '=')")
        rows.append(row(name, path, paper=paper, catalogue=layout))
    head = "| policy | episodes | coverage | IoU | kd (m) | kd sym (m) | R_CIK | flings (%) |"
    rule = "|---|---|---|---|---|---|---|---|"
    if paper:
        head, rule = head + " paper: Cov / IoU / KD |", rule + "---|"
    return "\n".join([head, rule, *rows])
