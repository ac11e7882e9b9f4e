"""Fold success of finished runs: each episode's final state against its task's folded target.

``garmentfw fold-eval NAME=RUN_DIR ...`` reads each recorded run (its ``config.yaml`` and MCAP
episodes; nothing is re-run): for every episode, the task's target folded state
(:func:`garmentfw.folding.folded_target`: the garment in its canonical flat pose folded by the
run's folder with privileged keypoints, on a simulator built from the run's ``sim``) and the
mean particle distance of the episode's final state to it; a fold succeeds below 0.03 m (the
aligned columns: the same, with the final state first moved rigidly on the table onto the
target). A target the arms cannot make (a fold step out of their reach on the canonical flat
garment) is no target: its episode counts as a failure and the row says how many there were. A row per
run: episodes, the success rate with its 95 % Wilson interval, the mean distance with its
bootstrap interval, and the reachable targets. Targets are computed once per task and garment,
shared by runs.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from garmentfw.config import build, component_node
from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.folding.config import DEFAULT_FOLDER
from garmentfw.folding.target import FOLD_SUCCESS_M, fold_success, folded_target
from garmentfw.metrics import aligned_particle_distance
from garmentfw.metrics.stats import Interval, mean_interval, proportion_interval
from garmentfw.registry import ComponentKind

__all__ = ["FoldEvaluation", "evaluate_folds", "fold_table", "score_folds"]


@dataclass(frozen=True)
class FoldEvaluation:
    """The fold results of one run."""

    name: str
    episodes: int
    success: Interval
    """Share of episodes that end within 0.03 m of their target, with a Wilson interval."""
    distance_m: Interval
    """Mean particle distance of the final states to their targets, metres."""
    per_episode: tuple[tuple[str, float, bool], ...]
    """(task id, distance in metres, success) of each episode."""
    reachable_targets: int
    """Episodes whose target the arms could make (every fold step within reach)."""
    aligned_success: Interval
    """The same success with each final state first moved rigidly on the table onto its
    target (:func:`garmentfw.metrics.aligned_particle_distance`): the fold, wherever it lies."""
    aligned_distance_m: Interval
    """Mean aligned particle distance, metres."""


def score_folds(name: str, finals: Sequence[tuple[str, np.ndarray, np.ndarray, bool]]) -> FoldEvaluation:
    """The fold evaluation of a run's final states against their targets.

    Args:
        name: The row's name.
        finals: Per episode (task id, final (N, 3) particle positions in metres, its target's
            positions, whether the arms could make that target); an unmade target fails.

    """
    rows, aligned = [], []
    for task_id, positions, target, made in finals:
        distance, ok = fold_success(positions, target)
        rows.append((task_id, distance, bool(ok and made)))
        aligned.append((aligned_particle_distance(positions, target), made))
    return FoldEvaluation(
        name=name, episodes=len(rows),
        success=proportion_interval(sum(ok for *_, ok in rows), len(rows)),
        distance_m=mean_interval([d for _, d, _ in rows]), per_episode=tuple(rows),
        reachable_targets=sum(made for _, made in aligned),
        aligned_success=proportion_interval(
            sum(a < FOLD_SUCCESS_M and made for a, made in aligned), len(rows)),
        aligned_distance_m=mean_interval([a for a, _ in aligned]))


def _config(run_dir: Path) -> Any:
    from omegaconf import OmegaConf

    path = run_dir / "config.yaml"
    if not path.is_file():
        raise ConfigError(f"{run_dir}: no config.yaml; give NAME=RUN_DIR of a finished garmentfw "
                          "run with recorded episodes (recorder=mcap)")
    return OmegaConf.load(path)


def evaluate_folds(runs: Iterable[str]) -> list[FoldEvaluation]:
    """The fold evaluation of each ``NAME=RUN_DIR``, in order.

    Raises:
        ConfigError: An item is not ``NAME=RUN_DIR`` of a recorded run.

    """
    from garmentfw.garments import build_mesh
    from garmentfw.record import iter_episodes

    targets: dict[tuple[str, str], tuple[np.ndarray, bool]] = {}
    results = []
    for item in runs:
        name, _, folder = item.partition("=")
        if not name or not folder:
            raise ConfigError(f"{item!r}: give NAME=RUN_DIR")
        run_dir = Path(folder)
        cfg = _config(run_dir)
        sim = build(ComponentKind.SIMULATOR, cfg.sim)
        folder_node = component_node(cfg.policy.get("folder"), DEFAULT_FOLDER)
        fold_folder = build(ComponentKind.FOLDER, folder_node)
        fold_step = build(ComponentKind.PRIMITIVE, cfg.primitives.fold_step)
        finals = []
        try:
            episodes = list(iter_episodes(run_dir, allow_incomplete=True, frames=False))
        except GarmentfwError as error:
            raise ConfigError(f"{item}: {error}") from None
        for episode in tqdm(episodes, desc=f"fold targets {name}", unit="task", disable=None):
            task = episode.meta.task
            state = (episode.steps[-1].after if episode.steps else None)
            if state is None or state.state is None:
                raise ConfigError(f"{item}: episode {episode.meta.episode_id} has no recorded "
                                  "privileged state to compare")
            key = (task.task_id, repr(sorted(dict(folder_node).items())))
            if key not in targets:
                rest = build_mesh(task.garment).rest_positions
                same = len(rest) == len(state.state.particle_positions)  # else the sim's own
                made = folded_target(sim, task, fold_folder, fold_step,
                                     flat_positions=rest if same else None)
                targets[key] = (made.positions.copy(), all(made.reachable))
            target, target_reachable = targets[key]
            finals.append((task.task_id, state.state.particle_positions, target, target_reachable))
        close = getattr(sim, "close", None)
        if callable(close):
            close()
        if not finals:
            raise ConfigError(f"{item}: no recorded episodes")
        results.append(score_folds(name, finals))
    return results


def fold_table(results: Iterable[FoldEvaluation]) -> str:
    """The Markdown table of fold evaluations."""
    lines = ["| run | episodes | fold success | mean particle distance (m) | aligned: fold success "
             "| aligned: distance (m) | reachable targets |", "|---|---|---|---|---|---|---|"]
    for r in results:
        cells = [f"{i.mean:.2f} [{i.low:.2f}, {i.high:.2f}]" if share else
                 f"{i.mean:.3f} [{i.low:.3f}, {i.high:.3f}]"
                 for i, share in ((r.success, True), (r.distance_m, False), (r.aligned_success, True),
                                  (r.aligned_distance_m, False))]
        lines.append(f"| {r.name} | {r.episodes} | {' | '.join(cells)} | {r.reachable_targets} |")
    return "\n".join(lines)
