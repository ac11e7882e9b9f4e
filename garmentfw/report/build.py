"""``garmentfw report RUNS... --out DIR``: the report of finished runs, as a catalogue lays it out.

The output folder holds ``index.html`` (self-contained: inline CSS, no script, images beside
it), ``tables.md`` (every table in Markdown), one CSV per table (the catalogue's: ``runs.csv``
for the core's, ``table1.csv`` ... ``folding.csv`` for the paper's) and ``provenance.csv``,
``budgets.csv``, ``figure6.png`` / ``figure6.svg`` (coverage and IoU against step), ``strips/<row>.png``,
``configs/<row>.yaml`` (each run's resolved config) and ``report.json`` (what was built from
what). It is written into a hidden sibling folder and renamed into place: a failure leaves no
half-written folder, and an earlier report in ``DIR`` is replaced only once the new one is whole.
"""

from __future__ import annotations

import csv
import io
import json
import shutil
import tempfile
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from tqdm import tqdm

from garmentfw.errors import ConfigError
from garmentfw.report.catalogue import Catalogue, PaperNumbers, TableSpec, catalogue_named
from garmentfw.report.figures import Strip, plot_figure6, render_median_strip
from garmentfw.report.folds import fold_results
from garmentfw.report.html import Page, render_page
from garmentfw.report.provenance import Provenance, provenance_of
from garmentfw.report.runs import Selection, select_runs
from garmentfw.report.stats import eval_stats
from garmentfw.report.tables import RowInput, Table, budget_table, eval_table, fold_table, to_csv, to_markdown

__all__ = ["FOLD_TARGETS", "REPORT_FORMAT", "build_report"]

REPORT_FORMAT = "garmentfw-report"
"""``format`` of ``report.json``; a folder holding one may be replaced by a new report."""

FOLD_TARGETS = ("recorded", "simulate")
"""Where fold targets come from: the gt_flat runs' recordings, or the simulator (fold-eval)."""


def _check_out(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out} is a file; give a folder for the report")
    if out.is_dir() and any(out.iterdir()):
        marker = out / "report.json"
        try:
            earlier = json.loads(marker.read_text()).get("format") if marker.is_file() else None
        except (OSError, ValueError):
            earlier = None
        if earlier != REPORT_FORMAT:
            raise ConfigError(f"--out {out} exists and holds something other than a garmentfw report; "
                              "give a new or empty folder")
    parent = out.resolve().parent
    if not parent.is_dir():
        raise ConfigError(f"--out {out}: its parent folder {parent} does not exist; create it first")


def _row_inputs(spec: TableSpec, catalogue: Catalogue, selection: Selection, budgets: dict[str, str],
                folds: dict[str, Any]) -> list[RowInput]:
    rows = []
    for key, candidates in spec.rows:
        row = catalogue.row(key)
        paper = row.paper or PaperNumbers()
        source = next((k for k in candidates if k in selection.runs), "")
        if not source:
            if row.optional and key not in selection.missing:
                continue
            gap = selection.missing.get(key)
            rows.append(RowInput(key, row.label, paper, missing=gap.reason if gap else "",
                                 run_dir=str(gap.path) if gap else ""))
            continue
        run = selection.runs[source]
        fold = folds.get(source)
        rows.append(RowInput(key, row.label, paper, source=source, run_dir=str(run.path), budget=budgets[source],
                             eval_stats=eval_stats(run.summary) if spec.kind == "eval" else None,
                             fold=fold if fold is not None and not isinstance(fold, str) else None))
    return rows


def _strips(selection: Selection, catalogue: Catalogue, folds: dict[str, Any], folder: Path) -> list[Strip]:
    """Strips of the figure's rows and the fold rows that have runs."""
    methods = [k for k in catalogue.figure_rows(tuple(selection.runs)) if k in selection.runs]
    fold_rows = catalogue.fold_rows()
    fold_keys = [k for k in selection.runs if k in fold_rows]
    strips = []
    for key in tqdm([*methods, *fold_keys], desc="episode strips", unit="run", disable=None):
        run = selection.runs[key]
        relative = f"strips/{key}.png"
        fold = folds.get(key)
        if key in fold_keys and fold is not None and not isinstance(fold, str):
            scores = [distance for _, distance, _ in fold.per_episode]
            strips.append(render_median_strip(key, run.path, run.summary, folder / relative, relative=relative,
                                              scores=scores, score_name="fold distance (m)", last=True))
        else:
            strips.append(render_median_strip(key, run.path, run.summary, folder / relative, relative=relative))
    return strips


def _provenance_csv(items: Sequence[Provenance]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["row", "label", "run_dir", "git_revision", "garmentfw", "seed", "num_workers", "episodes",
                     "budget", "checkpoints", "weights_sha256"])
    for p in items:
        writer.writerow([p.key, p.label, p.run_dir, p.git_revision, p.versions.get("garmentfw", ""), p.seed,
                         p.num_workers, p.episodes, p.budget,
                         " ".join(f"{c.role}={c.folder}" for c in p.checkpoints),
                         " ".join(c.weights_sha256 for c in p.checkpoints)])
    return buffer.getvalue()


def _notes(selection: Selection, folds: dict[str, Any]) -> list[str]:
    notes = [f"{path}: not shown, {why}" for path, why in selection.skipped]
    notes += [f"{k}: not run ({gap.reason})" for k, gap in selection.missing.items()]
    notes += [f"{k}: {why}" for k, why in folds.items() if isinstance(why, str)]
    notes.append("Cov and IoU are in %, KD in metres (the paper does not state its KD unit: compare "
                 "rankings, not values); R_CIK with alpha 0.2, beta 0.4 and r_k = -kd_norm clipped to "
                 "[-1, 0]. Intervals: 95 % percentile bootstrap over the episodes (fold success: Wilson).")
    return notes


def _write(folder: Path, page: Page, tables: Sequence[Table], selection: Selection, meta: dict[str, Any]) -> None:
    (folder / "configs").mkdir(exist_ok=True)
    for key, run in selection.runs.items():
        (folder / "configs" / f"{key}.yaml").write_text(run.config_text)
    for table in tables:
        (folder / f"{table.ident}.csv").write_text(to_csv(table))
    (folder / "provenance.csv").write_text(_provenance_csv(page.provenance))
    (folder / "tables.md").write_text(f"# {page.title}\n\n{page.meta}\n\n" + "\n".join(to_markdown(t) for t in tables))
    (folder / "index.html").write_text(render_page(page))
    (folder / "report.json").write_text(json.dumps(meta, indent=2))


def _replace(folder: Path, out: Path) -> None:
    """Move the finished ``folder`` to ``out``, replacing an earlier report only now."""
    old = None
    if out.exists():
        old = out.with_name(f".{out.name}.old-{datetime.now(UTC):%Y%m%d%H%M%S%f}")
        out.rename(old)
    folder.rename(out)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def build_report(items: Sequence[str], out: str | Path, *, allow_missing: bool = False,
                 fold_targets: str = "recorded", strips: bool = True, catalogue: str | None = None) -> Path:
    """Build the report of the runs ``items`` (see :func:`garmentfw.report.runs.select_runs`) in ``out``.

    Args:
        items: ``NAME=RUN_DIR``, ``RUN_DIR`` or sweep directories.
        out: The report folder (new, empty, or an earlier report, which is replaced).
        allow_missing: Show a named run that is missing or unfinished as "not run".
        fold_targets: ``recorded`` (targets are the gt_flat runs' final states) or ``simulate``.
        strips: Draw the episode strips (the slowest part: a few seconds per run).
        catalogue: The catalogue's name (:func:`~garmentfw.report.catalogue.catalogue_named`; None:
            the one a plugin registers, else the core's row per run).

    Raises:
        ConfigError: Bad input (see :func:`~garmentfw.report.runs.select_runs`), an unusable
            ``out``, an unknown ``fold_targets`` or catalogue; nothing is written then.

    """
    from garmentfw.rollout.provenance import git_revision, versions

    out = Path(out)
    if fold_targets not in FOLD_TARGETS:
        raise ConfigError(f"--fold-targets {fold_targets!r}: give one of {', '.join(FOLD_TARGETS)}")
    _check_out(out)
    layout = catalogue_named(catalogue)
    selection = select_runs(items, allow_missing=allow_missing, catalogue=layout)
    steps = layout.reference_env_steps
    provenance = [provenance_of(run, reference_steps=steps) for run in selection.runs.values()]
    budgets = {p.key: p.budget for p in provenance}
    fold_rows = layout.fold_rows()
    fold_runs = {k: r for k, r in selection.runs.items() if k in fold_rows}
    folds: dict[str, Any] = fold_results(fold_runs, list(layout.categories), targets=fold_targets) if fold_runs else {}
    specs = layout.tables_for((*selection.runs, *(k for k in selection.missing if k not in selection.runs)))
    tables = [eval_table(spec, _row_inputs(spec, layout, selection, budgets, folds)) if spec.kind == "eval"
              else fold_table(spec, _row_inputs(spec, layout, selection, budgets, folds),
                              {k: v for k, v in folds.items() if isinstance(v, str)})
              for spec in specs]
    tables.append(budget_table(provenance, steps))
    revision = git_revision() or "unknown"
    built = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    meta_line = (f"Built {built} by garmentfw report at revision {revision} from {len(selection.runs)} finished "
                 f"run directories (nothing was re-run; fold targets: {fold_targets}). {layout.summary}")
    out.resolve().parent.mkdir(parents=True, exist_ok=True)
    folder = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.resolve().parent))
    try:
        methods = [(layout.row(k).label, selection.runs[k].summary, layout.row(k).optional)
                   for k in layout.figure_rows(tuple(selection.runs)) if k in selection.runs]
        if methods:
            plot_figure6(methods, folder / "figure6.png", folder / "figure6.svg")
        page = Page(title=layout.title, meta=meta_line, tables=tables,
                    figure="figure6.png" if methods else None,
                    figure_note="" if methods else layout.no_figure,
                    figure_title=layout.figure_title, figure_lines=layout.figure_lines,
                    strips=_strips(selection, layout, folds, folder) if strips else (),
                    strips_note="Episode strips not drawn (--no-strips)." if not strips else "No run to show.",
                    provenance=provenance, notes=_notes(selection, folds),
                    config_files={k: f"configs/{k}.yaml" for k in selection.runs})
        meta = {"format": REPORT_FORMAT, "version": 1, "built": built, "git_revision": revision,
                "catalogue": layout.name,
                "versions": versions(), "inputs": list(items), "fold_targets": fold_targets,
                "rows": {k: str(r.path) for k, r in selection.runs.items()},
                "missing": {k: gap.reason for k, gap in selection.missing.items()},
                "skipped": [[str(p), why] for p, why in selection.skipped]}
        _write(folder, page, tables, selection, meta)
        folder.chmod(0o755)
        _replace(folder, out)
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise
    return out
