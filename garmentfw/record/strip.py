"""A frame strip of a recorded episode, rendered from its MCAP file (docs, quick looks).

Top row: the top camera image before each step, with the chosen picks (circles) and places
(crosses); middle row: the depth image; bottom row: a side view (x, z) of the cloth particles in
the dense frames recorded during the step, darker to lighter in time (without dense frames: the
particles of the state the step starts from). The last column is the final observation.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from garmentfw.errors import RecordingError
from garmentfw.record.reader import read_episode
from garmentfw.types import Observation, StepRecord

__all__ = ["render_strip"]


def render_strip(source: Path | str, output: Path | str, *, max_steps: int = 6,
                 last: bool = False, dpi: int = 110) -> Path:
    """Render ``max_steps`` steps of the episode file ``source`` to the PNG ``output``.

    The first ones, or with ``last`` the last ones (an unfold-then-fold episode's folds).

    Raises:
        RecordingError: The file cannot be read or has no complete step.

    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    episode = read_episode(source, allow_incomplete=True)
    steps = episode.steps[-max_steps:] if last else episode.steps[:max_steps]
    if not steps:
        raise RecordingError(f"{source}: no complete step to draw")
    observations = [s.before for s in steps] + [steps[-1].after]
    depth_range = (min(float(o.depth.min()) for o in observations),
                   max(float(o.depth.max()) for o in observations))
    columns = len(observations)
    figure, axes = plt.subplots(3, columns, figsize=(1.9 * columns, 6.4), squeeze=False)
    for column, observation in enumerate(observations):
        top, bottom, side = axes[0, column], axes[1, column], axes[2, column]
        _side_view(side, steps[column] if column < len(steps) else None, observation)
        top.imshow(observation.rgb)
        bottom.imshow(observation.depth, cmap="viridis", vmin=depth_range[0], vmax=depth_range[1])
        if column < len(steps):
            step = steps[column]
            action = step.action
            if action.picks_pixel is not None:
                picks = np.asarray(action.picks_pixel)
                top.scatter(picks[:, 1], picks[:, 0], s=40, facecolors="none",
                            edgecolors="yellow", linewidths=1.5)
            if action.places_pixel is not None:
                places = np.asarray(action.places_pixel)
                top.scatter(places[:, 1], places[:, 0], s=40, marker="x", c="cyan")
            named = action.info.get("step")  # a fold step's name
            notes = [str(named)] if named else []
            notes += [] if step.reachable else ["out of reach"]
            title = f"step {step.index}: {action.kind}" + (f"\n{', '.join(notes)}" if notes else "")
        else:
            title = "final"
        coverage = (steps[column - 1].metrics.get("coverage") if column > 0 else None)
        caption = f"t={observation.sim_time_s:.1f} s"
        if coverage is not None:
            caption += f", cov {coverage:.2f}"
        top.set_title(title, fontsize=8)
        bottom.set_title(caption, fontsize=7)
        for axis in (top, bottom, side):
            axis.set_xticks([])
            axis.set_yticks([])
    figure.suptitle(f"{episode.meta.episode_id} ({episode.meta.task.task_id}), from "
                    f"{Path(source).name}", fontsize=9)
    figure.tight_layout()
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(output, dpi=dpi)
    plt.close(figure)
    return output


def _side_view(axis: Any, step: StepRecord | None, observation: Observation) -> None:
    """Particles seen from the front (x right, z up) in up to 6 dense frames of the step."""
    import matplotlib.pyplot as plt

    clouds = [f.particle_positions for f in step.frames] if step is not None else []
    if len(clouds) > 6:
        clouds = [clouds[i] for i in np.linspace(0, len(clouds) - 1, 6).round().astype(int)]
    before = False  # no dense frames: the particles of the state the step starts from
    if not clouds and observation.state is not None:
        clouds, before = [observation.state.particle_positions], True
    colours = plt.get_cmap("plasma")(np.linspace(0.0, 0.85, max(len(clouds), 1)))
    for cloud, colour in zip(clouds, colours, strict=False):
        if len(cloud):
            axis.scatter(cloud[:, 0], cloud[:, 2], s=0.5, color=colour)
    axis.set_xlim(-0.8, 0.8)
    axis.set_ylim(-0.05, 0.9)
    axis.axhline(0.0, color="0.5", linewidth=0.8)
    title = "side view" if step is None or before else f"side view, {len(step.frames)} dense frames"
    axis.set_title(title, fontsize=7)
