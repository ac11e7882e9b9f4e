"""The report's figures: Figure 6 (coverage and IoU against step) and episode strips.

Figure 6 has one line per method, the mean over its episodes after each step (step 0: before
the first action; an episode that ended early keeps its final value), with the 95 % interval
band, from ``metrics.json`` ``per_step``. A strip is the existing ``garmentfw inspect --strip``
rendering (:func:`garmentfw.record.strip.render_strip`) of a run's median episode.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from garmentfw.errors import GarmentfwError
from garmentfw.report.stats import per_step

__all__ = ["Strip", "median_episode", "plot_figure6", "render_median_strip"]

_PANELS = (("coverage", "coverage"), ("iou", "IoU"))


@dataclass(frozen=True)
class Strip:
    """An episode strip of a row, or why there is none."""

    key: str
    image: str = ""
    """The PNG's path relative to the report folder (empty: none drawn)."""
    episode: str = ""
    """Which episode: its id, task and the value it was chosen by."""
    note: str = ""
    """Why no strip was drawn."""


def plot_figure6(curves: Sequence[tuple[str, Mapping[str, Any], bool]], out_png: Path, out_svg: Path) -> None:
    """Write Figure 6 of ``(label, metrics.json, dashed)`` curves as a PNG and an SVG.

    ``dashed`` draws a reference line (the random and scripted bounds) apart from the methods.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from garmentfw.learning.plots import save_figure

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for axis, (key, name) in zip(axes, _PANELS, strict=True):
        for index, (label, summary, dashed) in enumerate(curves):
            steps, mean, low, high = per_step(summary, key)
            if not len(steps):
                continue
            colour = plt.get_cmap("tab10")(index % 10)
            axis.plot(steps, mean, marker="o", markersize=3, color=colour, label=label,
                      linestyle="--" if dashed else "-")
            axis.fill_between(steps, low, high, color=colour, alpha=0.15, linewidth=0)
        axis.set(xlabel="step (decisions)", ylabel=f"{name} (mean, 95 % interval)",
                 title=f"{name} against step")
        axis.grid(alpha=0.3)
    axes[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    out_svg.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_svg)
    save_figure(fig, out_png)


def median_episode(values: Sequence[tuple[int, float]]) -> int:
    """The index of the median of ``(index, value)`` pairs (the lower one of an even count)."""
    ordered = sorted(values, key=lambda pair: (pair[1], pair[0]))
    return ordered[(len(ordered) - 1) // 2][0]


def _recording(run_dir: Path, recorded: str | None) -> Path | None:
    if not recorded:
        return None
    path = Path(recorded)
    if path.is_file():
        return path
    moved = run_dir / "episodes" / path.name  # the run folder was moved or copied
    return moved if moved.is_file() else None


def render_median_strip(key: str, run_dir: Path, summary: Mapping[str, Any], out: Path, *,
                        relative: str, scores: Sequence[float] | None = None,
                        score_name: str = "final coverage", last: bool = False) -> Strip:
    """The strip of a run's median episode by ``scores`` (default: final coverage).

    A run without recordings (``recorder=none``) or whose recording cannot be read gets a
    :class:`Strip` with a ``note`` instead of an image.
    """
    episodes = summary.get("episodes", [])
    if not episodes:
        return Strip(key, note="the run has no episodes")
    if scores is None:
        scores = [float(e.get("final", {}).get("coverage", np.nan)) for e in episodes]
    index = median_episode([(i, s) for i, s in enumerate(scores) if np.isfinite(s)] or [(0, 0.0)])
    episode = episodes[index]
    chosen = (f"{episode.get('episode_id', index)} (task {episode.get('task_id')}), the median "
              f"{score_name} {scores[index]:.3f} of {len(episodes)} episodes")
    source = _recording(run_dir, episode.get("recording"))
    if source is None:
        return Strip(key, episode=chosen, note="no recording: the run was made with recorder=none "
                     "(rerun it with recorder=mcap to see its episodes)")
    from garmentfw.record.strip import render_strip

    try:
        render_strip(source, out, max_steps=6, last=last, dpi=80)
    except GarmentfwError as error:
        return Strip(key, episode=chosen, note=f"the recording cannot be drawn: {error}")
    return Strip(key, image=relative, episode=chosen)
