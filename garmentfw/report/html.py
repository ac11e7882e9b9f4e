"""The report's HTML page: self-contained (inline CSS, no script, images as files beside it)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from html import escape

from garmentfw.report.checkpoints import CheckpointInfo, recipe_text
from garmentfw.report.figures import Strip
from garmentfw.report.provenance import Provenance
from garmentfw.report.tables import OURS_COLUMNS, Table

__all__ = ["Page", "render_page"]

_CSS = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 90em; color: #111; background: #fff;
       line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 1.8em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.85em; }
th, td { border: 1px solid #999; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #e8e8e8; } td.num { text-align: right; white-space: nowrap; }
tr.notrun td { color: #666; font-style: italic; }
.caption, .meta, .note { color: #333; font-size: 0.9em; }
.note { background: #f4f4f4; border-left: 3px solid #999; padding: 0.3em 0.6em; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.8em; }
details { margin: 0.4em 0; } summary { cursor: pointer; }
code { font-size: 0.9em; }
"""


@dataclass(frozen=True)
class Page:
    """Everything the page shows."""

    title: str
    meta: str
    """One paragraph: what built the page, from what."""
    tables: Sequence[Table]
    figure: str | None
    """The figure's PNG (relative path), or None with ``figure_note`` saying why."""
    figure_note: str = ""
    figure_title: str = "Coverage and IoU against step"
    """The figure's heading; the navigation names it by the part before a colon."""
    figure_lines: str = "one line per run (dashed: optional rows)"
    """What the figure's lines are, for its caption."""
    strips: Sequence[Strip] = ()
    strips_note: str = "no row to show"
    """Shown when there is no strip."""
    provenance: Sequence[Provenance] = ()
    notes: Sequence[str] = ()
    """Runs given but not shown, rows not run, and why."""
    config_files: Mapping[str, str] = field(default_factory=dict)
    """Row key -> its copied config.yaml (relative path)."""


def _table(table: Table, labels: Mapping[str, str]) -> str:
    head = "".join(f"<th>{escape(h)}</th>" for h in table.header)
    body = []
    for cells, source in zip(table.rows, table.sources, strict=True):
        parts = []
        for index, cell in enumerate(cells):
            text = escape(cell)
            if index == 0 and source:
                text = (f'<a href="#run-{escape(source)}" title="provenance of '
                        f'{escape(labels.get(source, source))}">{text}</a>')
            if not source and index == 1:  # not run: the reason across the run's own columns
                parts.append(f'<td colspan="{OURS_COLUMNS}">{text}</td>')
            elif not source and 1 < index <= OURS_COLUMNS:
                continue
            elif 0 < index <= table.numeric:
                parts.append(f'<td class="num">{text}</td>')
            else:
                parts.append(f"<td>{text}</td>")
        row_class = "" if source else ' class="notrun"'
        body.append(f"<tr{row_class}>{''.join(parts)}</tr>")
    return (f'<section id="{table.ident}"><h2>{escape(table.title)}</h2>'
            f'<p class="caption">{escape(table.caption)} CSV: <a href="{table.ident}.csv">{table.ident}.csv</a>.</p>'
            f'<table id="{table.ident}-table"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(body)}</tbody></table></section>')


def _checkpoint(info: CheckpointInfo) -> str:
    if info.problem:
        return f"<li>{escape(info.role)}: {escape(info.problem)}</li>"
    same = "matches" if info.weights_sha256 == info.recorded_sha256 else "DIFFERS from"
    shipped = (f" (the weights of the shipped <code>{escape(info.shipped)}</code>)"
               if info.shipped and info.shipped != info.checkpoint else "")
    progress = ", ".join(f"{k} {v:,}" if isinstance(v, int) else f"{k} {v}" for k, v in info.progress.items())
    return (f"<li>{escape(info.role)}: <code>{escape(info.component)}</code> checkpoint "
            f"<code>{escape(info.checkpoint)}</code>{shipped} at <code>{escape(str(info.folder))}</code>; "
            f"weights.safetensors sha256 <code>{escape(info.weights_sha256)}</code> ({same} the one "
            f"checkpoint.json recorded)"
            + (f"<br>trained: {escape(progress)}" if progress else "")
            + f"<br>recipe: {escape(recipe_text(info))}</li>")


def _provenance(item: Provenance, config_file: str) -> str:
    versions = ", ".join(f"{k} {v}" for k, v in item.versions.items()) or "not recorded"
    rows = [("run directory", f"<code>{escape(item.run_dir)}</code>"),
            ("row from", "its name on the command line" if item.named else "its config"),
            ("git revision", f"<code>{escape(item.git_revision)}</code>"),
            ("seed, workers", escape(f"{item.seed}, {item.num_workers}")),
            ("episodes", escape(f"{item.episodes} ({item.wall_time_s:.0f} s of episode wall time)")),
            ("training budget", escape(item.budget)),
            ("versions", escape(versions))]
    if item.overrides:
        rows.append(("Hydra overrides", f"<code>{escape(' '.join(item.overrides))}</code>"))
    table = "".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in rows)
    checkpoints = "".join(_checkpoint(i) for i in item.checkpoints) or "<li>none</li>"
    return (f'<details id="run-{escape(item.key)}"><summary><b>{escape(item.label)}</b> '
            f'(<code>{escape(item.key)}</code>): <code>{escape(item.run_dir)}</code></summary>'
            f'<table class="kv">{table}</table><p>Checkpoints:</p><ul>{checkpoints}</ul>'
            f'<details><summary>resolved config (<a href="{escape(config_file)}">{escape(config_file)}</a>)'
            f'</summary><pre>{escape(item.config_text)}</pre></details></details>')


def _strip(strip: Strip, label: str) -> str:
    what = f" {escape(strip.episode)}." if strip.episode else ""
    if not strip.image:
        return f'<p class="note"><b>{escape(label)}</b>:{what} {escape(strip.note)}</p>'
    return (f'<figure id="strip-{escape(strip.key)}"><img src="{escape(strip.image)}" '
            f'alt="episode strip of {escape(label)}"><figcaption><b>{escape(label)}</b>:{what}'
            "</figcaption></figure>")


def render_page(page: Page) -> str:
    """The page's HTML."""
    labels = {p.key: p.label for p in page.provenance}
    after = ("folding", "budgets")  # below the figure
    eval_tables = [t for t in page.tables if t.ident not in after]
    fold_tables = [t for t in page.tables if t.ident in after]
    nav = " | ".join(f'<a href="#{t.ident}">{escape(t.title.split(":")[0])}</a>' for t in page.tables)
    nav += (f' | <a href="#figure6">{escape(page.figure_title.split(":")[0])}</a> | <a href="#strips">episodes</a>'
            ' | <a href="#provenance">provenance</a>')
    if page.figure:
        figure = (f'<figure><img id="figure6-image" src="{escape(page.figure)}" alt="coverage and IoU '
                  'against step"><figcaption>Mean coverage and IoU over each run\'s episodes after each '
                  'decision (step 0: before the first; an episode that ended early keeps its last value), '
                  f'{escape(page.figure_lines)}, with its 95 % interval band. '
                  'Also as <a href="figure6.svg">SVG</a>.</figcaption></figure>')
    else:
        figure = f'<p class="note">{escape(page.figure_note)}</p>'
    strips = "".join(_strip(s, labels.get(s.key, s.key)) for s in page.strips) or (
        f'<p class="note">{escape(page.strips_note)}</p>')
    notes = "".join(f"<li>{escape(n)}</li>" for n in page.notes)
    provenance = "".join(_provenance(p, page.config_files.get(p.key, "")) for p in page.provenance)
    return "\n".join([
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{escape(page.title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{escape(page.title)}</h1>", f'<p class="meta">{escape(page.meta)}</p>', f"<nav>{nav}</nav>",
        *(_table(t, labels) for t in eval_tables),
        f'<section id="figure6"><h2>{escape(page.figure_title)}</h2>{figure}</section>',
        *(_table(t, labels) for t in fold_tables),
        '<section id="strips"><h2>Episodes: the median episode of each method</h2>'
        '<p class="caption">The <code>garmentfw inspect --strip</code> rendering of the episode with '
        'the median final coverage (fold rows: the median fold distance, its last steps): top camera '
        'before each step with picks (circles) and places (crosses), depth, and a side view.</p>'
        f"{strips}</section>",
        '<section id="provenance"><h2>Provenance of every row</h2><p class="caption">Each run\'s code '
        "revision, versions, seed, checkpoints (with the SHA-256 of their weights) and resolved config."
        f"</p>{provenance}</section>",
        f'<section id="notes"><h2>Notes</h2><ul>{notes}</ul></section>' if notes else "",
        "</body></html>", ""])
