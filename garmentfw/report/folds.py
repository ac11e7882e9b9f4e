"""Fold success of the fold rows, from their recordings (nothing is simulated by default).

A task's fold target (:func:`garmentfw.folding.folded_target`) is its garment in the canonical
flat pose folded by the run's folder with the simulator's privileged keypoints: exactly what
the category's ``gt_flat`` run does to each task (``task.flat=true``, no unfolding, ground-truth
keypoints, on a deterministic simulator). So the targets are that run's recorded final states,
and a target is made when each of its fold steps was within reach. Every fold row of the
category is then scored as ``garmentfw fold-eval`` scores it (success below 0.03 m, Wilson
intervals, the aligned columns), and against each task's ideal fold
(:func:`garmentfw.folding.evaluation.ideal_of_task`, from the episode's own first observation
and the row's folder; nothing simulated). ``targets="simulate"`` computes the targets anew with
:func:`garmentfw.folding.evaluation.evaluate_folds` instead (the simulator of each run).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from tqdm import tqdm

from garmentfw.config import build, component_node
from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.folding import DEFAULT_FOLDER
from garmentfw.folding.evaluation import (
    FoldEvaluation,
    IdealTarget,
    evaluate_folds,
    ideal_of_task,
    score_folds,
)
from garmentfw.registry import ComponentKind
from garmentfw.report.runs import RunRecord

__all__ = ["FinalState", "IdealCache", "final_states", "fold_key", "fold_results"]


def fold_key(category: str, condition: str) -> str:
    """The row key of a fold run: ``fold_<category>_<condition>`` (``gt_flat`` makes the targets)."""
    return f"fold_{category}_{condition}"


@dataclass(frozen=True, eq=False)
class FinalState:
    """An episode's last recorded state."""

    task_id: str
    positions: np.ndarray
    """(N, 3) particle positions, metres."""
    ideal: IdealTarget | None = None
    """The task's ideal fold by the run's folder (None: the first observation has no target)."""


IdealCache = dict[tuple[str, str], "IdealTarget | None"]
"""(task id, the folder's and simulator's configs as JSON) -> that task's ideal fold (shared by a
report's rows)."""


def final_states(run: RunRecord, ideals: IdealCache | None = None) -> list[FinalState]:
    """The final particle positions of every recorded episode of a run, in file order.

    ``ideals`` keeps each task's ideal fold per folder across the calls of one report, so the
    rows of a category that share a folder compute it once.

    Raises:
        ConfigError: The run has no recordings, or an episode has no step with privileged state.

    """
    from garmentfw.record import episode_files, iter_episodes

    if not list(episode_files(run.path)):
        raise ConfigError(f"{run.path}: no recorded episodes (a fold row needs recorder=mcap)")
    node = component_node((run.config.get("policy") or {}).get("folder"), DEFAULT_FOLDER)
    folder = build(ComponentKind.FOLDER, node)
    folder_key = json.dumps([node, run.config.get("sim")], sort_keys=True, default=str)
    ideals = {} if ideals is None else ideals
    states = []
    try:
        for episode in tqdm(iter_episodes(run.path, allow_incomplete=True, frames=False),
                            desc=f"final states {run.key}", unit="episode", disable=None, leave=False):
            after = episode.steps[-1].after if episode.steps else None
            if after is None or after.state is None:
                raise ConfigError(f"{run.path}: episode {episode.meta.episode_id} has no recorded "
                                  "privileged state to compare")
            task_id = episode.meta.task.task_id
            if (task_id, folder_key) not in ideals:
                ideals[task_id, folder_key] = _ideal(episode, folder)
            states.append(FinalState(task_id, after.state.particle_positions.copy(),
                                     ideals[task_id, folder_key]))
    except GarmentfwError as error:
        raise ConfigError(f"{run.path}: {error}") from None
    return states


def _ideal(episode: Any, folder: Any) -> IdealTarget | None:
    """The episode's task's ideal fold, or None.

    None when its first observation has no target or the folder cannot plan its garment (e.g.
    a towel for the heuristic folder).
    """
    first = episode.steps[0].before if episode.steps else None
    if first is None or first.target is None:
        return None
    try:
        return ideal_of_task(first, episode.meta.task, folder)
    except GarmentfwError:
        return None


def _made(run: RunRecord) -> dict[str, bool]:
    """Task id -> whether the gt_flat run made its target (every fold step within reach, folded)."""
    return {e["task_id"]: all(e.get("reachable") or [True])
            and str(e.get("stopped") or "folded").startswith("folded")
            for e in run.summary.get("episodes", [])}


def _score(key: str, states: list[FinalState], targets: Mapping[str, tuple[np.ndarray, bool]]) -> FoldEvaluation:
    finals = []
    for state in states:
        if state.task_id not in targets:
            raise ConfigError(f"row {key}: task {state.task_id} is not among the gt_flat run's tasks; "
                              "run both on the same task set (or use --fold-targets simulate)")
        target, made = targets[state.task_id]
        if target.shape != state.positions.shape:
            raise ConfigError(f"row {key}: task {state.task_id} has {len(state.positions)} particles, "
                              f"its target {len(target)}; use --fold-targets simulate")
        finals.append((state.task_id, state.positions, target, made))
    ideals = [s.ideal for s in states if s.ideal is not None]
    return score_folds(key, finals, ideals if len(ideals) == len(states) else None)


def _recorded(runs: Mapping[str, RunRecord], categories: list[str]) -> dict[str, FoldEvaluation | str]:
    results: dict[str, FoldEvaluation | str] = {}
    ideals: IdealCache = {}
    for category in categories:
        keys = [k for k in runs if k.startswith(fold_key(category, ""))]
        references = [runs[k] for k in keys if k.startswith(fold_key(category, "gt_flat"))]
        made: dict[str, tuple[list[FinalState], dict[str, tuple[np.ndarray, bool]]]] = {}
        for key in keys:
            reference = _reference(runs[key], references, runs.get(fold_key(category, "gt_flat")))
            if reference is None:
                results[key] = (f"no fold targets: give the {category} gt_flat run "
                                "(or --fold-targets simulate)")
                continue
            if reference.key not in made:
                done, states = _made(reference), final_states(reference, ideals)
                made[reference.key] = (states, {s.task_id: (s.positions, done.get(s.task_id, False))
                                                for s in states})
            reference_states, targets = made[reference.key]
            states = reference_states if key == reference.key else final_states(runs[key], ideals)
            results[key] = _score(key, states, targets)
    return results


def _reference(run: RunRecord, references: list[RunRecord], default: RunRecord | None) -> RunRecord | None:
    """The gt_flat run whose simulator settings are the row's (its rig, say), else ``default``."""
    same = [r for r in references if r.config.get("sim") == run.config.get("sim")]
    return same[0] if same else default


def fold_results(runs: Mapping[str, RunRecord], categories: list[str], *,
                 targets: str = "recorded") -> dict[str, FoldEvaluation | str]:
    """Row key -> its fold evaluation (or why it has none), for the fold rows of ``runs``.

    Args:
        runs: The fold rows' runs, by row key.
        categories: The categories to score.
        targets: ``recorded`` (the category's gt_flat run's final states) or ``simulate``.

    Raises:
        ConfigError: A run's recordings are missing or unreadable, or its tasks have no target.

    """
    if targets == "simulate":
        keys = list(runs)
        evaluations = evaluate_folds([f"{k}={runs[k].path}" for k in keys]) if keys else []
        return dict(zip(keys, evaluations, strict=True))
    return _recorded(runs, categories)
