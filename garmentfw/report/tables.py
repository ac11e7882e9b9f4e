"""The report's tables as records, and their Markdown and CSV forms.

Display cells give coverage and IoU in % (as the paper does), keypoint distance in metres (the
paper's KD unit is not stated: compare rankings, not values) and R_CIK dimensionless, each as
``mean [low, high]`` of the 95 % interval. The CSV columns hold the same numbers unrounded,
as fractions (``coverage_mean`` 0.64 is 64 %).
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from garmentfw.folding.evaluation import FoldEvaluation
from garmentfw.metrics.stats import Interval
from garmentfw.report.catalogue import PaperNumbers, TableSpec
from garmentfw.report.checkpoints import CheckpointInfo, recipe_text
from garmentfw.report.provenance import Provenance
from garmentfw.report.stats import EvalStats

__all__ = ["OURS_COLUMNS", "Cell", "RowInput", "Table", "budget_table", "eval_table", "fold_table", "to_csv",
           "to_markdown"]

Cell = str | float | int | None
"""A CSV value."""

NOT_RUN = "not run"

OURS_COLUMNS = 6
"""Columns after the label that hold a run's own numbers (episodes and five values)."""


@dataclass(frozen=True)
class RowInput:
    """What a table row is made of: its run's numbers, or why it has none."""

    key: str
    """The row key shown."""
    label: str = ""
    """How the page names the row."""
    paper: PaperNumbers = field(default_factory=PaperNumbers)
    """The row's published numbers (all None: none)."""
    source: str = ""
    """The row key of the run that fills it (may differ: Table 3's default is APS-Net's run)."""
    run_dir: str = ""
    eval_stats: EvalStats | None = None
    fold: FoldEvaluation | None = None
    budget: str = ""
    """The training budget of the row's learned parts."""
    missing: str = ""
    """Why there is no run (empty when there is one)."""


@dataclass(frozen=True)
class Table:
    """One table: display cells and the CSV's unrounded values."""

    ident: str
    title: str
    caption: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    csv_header: tuple[str, ...]
    csv_rows: tuple[tuple[Cell, ...], ...]
    row_keys: tuple[str, ...]
    """The row key of each row (the HTML links each to its provenance)."""
    sources: tuple[str, ...]
    """The key of the run filling each row ("" when not run)."""
    numeric: int = 0
    """How many columns after the first hold numbers (right-aligned in HTML)."""


def _cell(value: Interval | None, *, scale: float = 1.0, digits: int = 3) -> str:
    if value is None:
        return "-"
    return (f"{scale * value.mean:.{digits}f} [{scale * value.low:.{digits}f}, "
            f"{scale * value.high:.{digits}f}]")


def _values(value: Interval | None) -> tuple[Cell, Cell, Cell]:
    return (value.mean, value.low, value.high) if value is not None else (None, None, None)


def _paper(value: float | None, digits: int) -> str:
    return f"{value:.{digits}f}" if value is not None else "-"


def eval_table(spec: TableSpec, rows: Sequence[RowInput]) -> Table:
    """An evaluation table (coverage, IoU, KD, R_CIK beside the published numbers, when a row has any)."""
    with_paper = any(r.paper != PaperNumbers() for r in rows)
    with_r_cik = any(r.paper.r_cik is not None for r in rows)
    header = ["row", "episodes", "Cov (%)", "IoU (%)", "KD (m)", "KD sym (m)", "R_CIK", "flings (%)",
              *(["paper Cov (%)", "paper IoU (%)", "paper KD"] if with_paper else []),
              *(["paper R_CIK"] if with_r_cik else []), "training budget", "run"]
    csv_header = ["row", "label", "status", "run_dir", "episodes",
                  *(f"{m}_{s}" for m in ("coverage", "iou", "kd_m", "kd_sym_m", "r_cik") for s in ("mean", "low", "high")),
                  "fling_share", "paper_coverage_pct", "paper_iou_pct", "paper_kd", "paper_r_cik", "budget"]
    cells: list[tuple[str, ...]] = []
    values: list[tuple[Cell, ...]] = []
    for row in rows:
        paper, label = row.paper, row.label
        papers = ([_paper(paper.coverage_pct, 1), _paper(paper.iou_pct, 1), _paper(paper.kd, 3)] if with_paper
                  else []) + ([_paper(paper.r_cik, 3)] if with_r_cik else [])
        stats = row.eval_stats
        if stats is None:
            status = f"{NOT_RUN} ({row.missing})" if row.missing else NOT_RUN
            cells.append((label, status, *["-"] * 6, *papers, row.budget or "-", row.run_dir or "-"))
            values.append((row.key, label, status, row.run_dir, None, *[None] * 16, paper.coverage_pct,
                           paper.iou_pct, paper.kd, paper.r_cik, row.budget))
            continue
        share = f"{100.0 * stats.fling_share:.0f}" if stats.fling_share is not None else "-"
        cells.append((label, str(stats.episodes), _cell(stats.coverage, scale=100.0, digits=1),
                      _cell(stats.iou, scale=100.0, digits=1), _cell(stats.kd_m), _cell(stats.kd_sym_m),
                      _cell(stats.r_cik), share, *papers, row.budget, row.run_dir))
        values.append((row.key, label, "finished", row.run_dir, stats.episodes, *_values(stats.coverage),
                       *_values(stats.iou), *_values(stats.kd_m),
                       *_values(stats.kd_sym_m), *_values(stats.r_cik), stats.fling_share,
                       paper.coverage_pct, paper.iou_pct, paper.kd, paper.r_cik, row.budget))
    return Table(spec.ident, spec.title, spec.caption, tuple(header), tuple(cells), tuple(csv_header),
                 tuple(values), tuple(r.key for r in rows),
                 tuple(r.source if r.eval_stats is not None else "" for r in rows), numeric=len(header) - 3)


def fold_table(spec: TableSpec, rows: Sequence[RowInput], notes: Mapping[str, str]) -> Table:
    """The folding table: against the ideal fold, then the simulated target.

    Ideal fold: the share with a mask IoU above 0.8, the mean IoU; simulated target: success
    with Wilson intervals, distances, reachable targets.
    """
    header = ("row", "episodes", "success (IoU > 0.8, ideal fold)", "mask IoU (ideal fold)",
              "simulated target: fold success", "mean particle distance (m)", "aligned: fold success",
              "aligned: distance (m)", "reachable targets", "paper", "training budget", "run")
    csv_header = ("row", "label", "status", "run_dir", "episodes",
                  *(f"{m}_{s}" for m in ("ideal_success", "ideal_iou", "success", "distance_m",
                                         "aligned_success", "aligned_distance_m")
                    for s in ("mean", "low", "high")), "reachable_targets", "paper_fold", "budget")
    cells: list[tuple[str, ...]] = []
    values: list[tuple[Cell, ...]] = []
    for row in rows:
        label, paper = row.label, row.paper.fold or "-"
        fold = row.fold
        if fold is None:
            status = notes.get(row.key) or (f"{NOT_RUN} ({row.missing})" if row.missing else NOT_RUN)
            cells.append((label, status, "-", "-", "-", "-", "-", "-", "-", paper, row.budget or "-",
                          row.run_dir or "-"))
            values.append((row.key, label, status, row.run_dir, None, *[None] * 18, None, paper, row.budget))
            continue
        cells.append((label, str(fold.episodes), _cell(fold.ideal_success, digits=2),
                      _cell(fold.ideal_iou, digits=2), _cell(fold.success, digits=2), _cell(fold.distance_m),
                      _cell(fold.aligned_success, digits=2), _cell(fold.aligned_distance_m),
                      str(fold.reachable_targets), paper, row.budget, row.run_dir))
        values.append((row.key, label, "finished", row.run_dir, fold.episodes, *_values(fold.ideal_success),
                       *_values(fold.ideal_iou), *_values(fold.success),
                       *_values(fold.distance_m), *_values(fold.aligned_success),
                       *_values(fold.aligned_distance_m), fold.reachable_targets, paper, row.budget))
    return Table(spec.ident, spec.title, spec.caption, header, tuple(cells), csv_header, tuple(values),
                 tuple(r.key for r in rows), tuple(r.source if r.fold is not None else "" for r in rows),
                 numeric=OURS_COLUMNS)


def budget_table(provenance: Sequence[Provenance], reference_steps: int | None = None) -> Table:
    """Every checkpoint the rows use, once: what it was trained with, its hash, its rows.

    ``reference_steps``: the published budget (environment steps per method) each is a share of.
    """
    used: dict[tuple[str, str], list[str]] = {}
    infos: dict[tuple[str, str], CheckpointInfo] = {}
    for item in provenance:
        for info in item.checkpoints:
            key = (info.name, info.weights_sha256)
            used.setdefault(key, []).append(item.key)
            infos.setdefault(key, info)
    header = ("checkpoint", "env steps", "updates (offline)", "training episodes", "recipe", "weights sha256",
              "rows")
    csv_header = ("checkpoint", "component", "folder", "env_steps", "updates", "offline_updates",
                  "episodes", "epochs", "recipe", "weights_sha256", "recorded_sha256", "rows")
    cells: list[tuple[str, ...]] = []
    values: list[tuple[Cell, ...]] = []
    firsts: list[str] = []
    for key, rows in used.items():
        info = infos[key]
        progress = info.progress
        steps = progress.get("env_steps")
        share = f" ({100.0 * int(steps) / reference_steps:.1f} %)" if steps is not None and reference_steps else ""
        shown_steps = (f"{int(steps):,}{share}" if steps is not None
                       else f"{info.detector.get('epochs')} epochs" if info.detector else "-")
        updates = (f"{int(progress.get('updates', 0)):,} ({int(progress.get('offline_updates', 0)):,})"
                   if progress else "-")
        cells.append((info.name, shown_steps, updates, str(progress.get("episodes", "-")),
                       info.problem or recipe_text(info), info.weights_sha256[:16], ", ".join(rows)))
        values.append((info.name, info.component, str(info.folder or ""), steps, progress.get("updates"),
                       progress.get("offline_updates"), progress.get("episodes"), info.detector.get("epochs"),
                       info.problem or recipe_text(info), info.weights_sha256, info.recorded_sha256, " ".join(rows)))
        firsts.append(rows[0])
    return Table("budgets", "Training budgets of the checkpoints",
                 "Every checkpoint a row uses, from its checkpoint.json"
                 + (f"; env steps with their share of the paper's {reference_steps:,} per method" if reference_steps
                    else "") + ". The full SHA-256 and folder are in budgets.csv and under provenance.",
                 header, tuple(cells), csv_header, tuple(values), tuple(firsts), tuple(firsts), numeric=3)


def _escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def to_markdown(table: Table) -> str:
    """The table in Markdown, under its title and caption."""
    lines = [f"### {table.title}", "", table.caption, "",
             "| " + " | ".join(table.header) + " |", "|" + "---|" * len(table.header)]
    lines += ["| " + " | ".join(_escape(c) for c in row) + " |" for row in table.rows]
    return "\n".join(lines) + "\n"


def to_csv(table: Table) -> str:
    """The table's unrounded values as CSV (a header line, then a line per row)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(table.csv_header)
    writer.writerows(["" if v is None else repr(v) if isinstance(v, float) else v for v in row]
                     for row in table.csv_rows)
    return buffer.getvalue()
