"""Fold success of finished runs: each episode's final state against its task's folded targets.

``garmentfw fold-eval NAME=RUN_DIR ...`` reads each recorded run (its ``config.yaml`` and MCAP
episodes; nothing is re-run). Every episode is scored against two targets of its task:

- the **ideal fold** (:func:`garmentfw.folding.ideal.ideal_fold`: the folder's plan on the
  canonical flat pose, each step a reflection of its flap; no simulation makes it), aligned
  over the garment's symmetries and mirror (:func:`garmentfw.folding.ideal.score_fold`):
  success when the top-down masks have an IoU above 0.8 (the paper's real-world criterion),
  and the particle criterion (mean aligned distance below 0.03 m) beside it;
- the **simulated fold**: the task's target folded state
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

import dataclasses
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from garmentfw.config import build, component_node
from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.folding.config import DEFAULT_FOLDER
from garmentfw.folding.ideal import FoldScore, fold_mask, ideal_fold, score_fold
from garmentfw.folding.target import FOLD_SUCCESS_M, fold_success, folded_target
from garmentfw.metrics import aligned_particle_distance, particle_symmetries
from garmentfw.metrics.stats import Interval, mean_interval, proportion_interval
from garmentfw.registry import ComponentKind
from garmentfw.types import CameraModel, GarmentCategory, Observation, PrimitiveAction, TaskSpec

__all__ = ["FoldEvaluation", "IdealTarget", "evaluate_folds", "fold_table", "ideal_of_task", "ideal_target",
           "score_folds"]


@dataclass(frozen=True, eq=False)
class IdealTarget:
    """A task's ideal fold and what scoring against it needs."""

    positions: np.ndarray
    """(N, 3) particle positions of the ideal fold, metres."""
    flat_positions: np.ndarray
    """(N, 3) the canonical flat pose it was planned on (its symmetries), metres."""
    triangles: np.ndarray
    """(M, 3) the garment's triangles (its top-down mask)."""
    camera: CameraModel
    """The top-down observation camera."""
    symmetries: tuple[np.ndarray, ...]
    """The garment's particle relabellings (:func:`garmentfw.metrics.particle_symmetries`)."""
    mask: np.ndarray
    """The ideal fold's top-down mask (:func:`garmentfw.folding.ideal.fold_mask`)."""

    def score(self, positions: np.ndarray) -> FoldScore:
        """``positions`` (N, 3) against this ideal fold (:func:`~garmentfw.folding.ideal.score_fold`)."""
        return score_fold(positions, self.positions, self.flat_positions, self.triangles, self.camera,
                          symmetries=self.symmetries, ideal_mask=self.mask)


def ideal_of_task(observation: Observation, task: TaskSpec, folder: Any) -> IdealTarget:
    """The ideal fold of ``task``'s garment by ``folder``, from any recorded observation of it.

    The observation's target gives the canonical flat pose and its keypoints, the garment's
    mesh its thickness, the observation its camera, arms and triangles; ``folder`` plans on
    them. Nothing is simulated.

    Raises:
        ConfigError: The observation has no target or no privileged state.

    """
    from garmentfw.garments import build_mesh

    if observation.target is None or observation.state is None:
        raise ConfigError("the observation has no target or no privileged state: no ideal fold")
    mesh = build_mesh(task.garment)
    flat_positions = np.asarray(observation.target.particle_positions, np.float64)
    keypoints = {k: np.asarray(v, np.float64) for k, v in observation.target.keypoints_world.items()}
    flat = dataclasses.replace(observation, state=dataclasses.replace(
        observation.state, particle_positions=flat_positions.astype(np.float32), keypoints=keypoints))
    steps = folder.plan(flat, keypoints, GarmentCategory(task.garment.category))
    return ideal_target(flat, steps, thickness_m=mesh.layer_gap_m)


def ideal_target(flat: Observation, steps: Sequence[PrimitiveAction], *, thickness_m: float) -> IdealTarget:
    """The ideal fold of the garment of ``flat`` (an observation of it lying flat) by ``steps``.

    Raises:
        ConfigError: The observation has no privileged state.

    """
    if flat.state is None or flat.state.triangles is None:
        raise ConfigError("the simulator reports no privileged state with triangles: no ideal fold")
    rest = np.asarray(flat.state.particle_positions, np.float64)
    folded = ideal_fold(rest, steps, thickness_m=thickness_m)
    triangles = np.asarray(flat.state.triangles)
    return IdealTarget(positions=folded, flat_positions=rest, triangles=triangles, camera=flat.camera,
                       symmetries=particle_symmetries(rest), mask=fold_mask(folded, triangles, flat.camera))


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
    ideal_success: Interval | None = None
    """Share of episodes whose aligned top-down mask has an IoU above 0.8 with the ideal fold's
    (:class:`IdealTarget`), with a Wilson interval; None without ideal targets."""
    ideal_iou: Interval | None = None
    """Mean IoU with the ideal fold's mask."""
    ideal_particle_success: Interval | None = None
    """Share of episodes within 0.03 m of the ideal fold (aligned over symmetries and mirror)."""
    ideal_distance_m: Interval | None = None
    """Mean particle distance to the ideal fold (aligned over symmetries and mirror), metres."""


def score_folds(name: str, finals: Sequence[tuple[str, np.ndarray, np.ndarray, bool]],
                ideals: Sequence[IdealTarget] | None = None) -> FoldEvaluation:
    """The fold evaluation of a run's final states against their targets.

    Args:
        name: The row's name.
        finals: Per episode (task id, final (N, 3) particle positions in metres, its target's
            positions, whether the arms could make that target); an unmade target fails.
        ideals: Per episode its task's ideal fold (the ``ideal_*`` fields), or None.

    """
    rows, aligned = [], []
    for task_id, positions, target, made in finals:
        distance, ok = fold_success(positions, target)
        rows.append((task_id, distance, bool(ok and made)))
        aligned.append((aligned_particle_distance(positions, target), made))
    scores = ([i.score(positions) for i, (_, positions, _, _) in zip(ideals, finals, strict=True)]
              if ideals is not None else None)
    return FoldEvaluation(
        ideal_success=None if scores is None else proportion_interval(
            sum(s.success for s in scores), len(scores)),
        ideal_iou=None if scores is None else mean_interval([s.iou for s in scores]),
        ideal_particle_success=None if scores is None else proportion_interval(
            sum(s.distance_m < FOLD_SUCCESS_M for s in scores), len(scores)),
        ideal_distance_m=None if scores is None else mean_interval([s.distance_m for s in scores]),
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

    targets: dict[tuple[str, str], tuple[np.ndarray, bool, IdealTarget]] = {}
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
        finals, ideals = [], []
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
                mesh = build_mesh(task.garment)
                same = len(mesh.rest_positions) == len(state.state.particle_positions)  # else the sim's own
                made = folded_target(sim, task, fold_folder, fold_step,
                                     flat_positions=mesh.rest_positions if same else None)
                targets[key] = (made.positions.copy(), all(made.reachable),
                                ideal_of_task(episode.steps[0].before, task, fold_folder))
            target, target_reachable, ideal = targets[key]
            finals.append((task.task_id, state.state.particle_positions, target, target_reachable))
            ideals.append(ideal)
        close = getattr(sim, "close", None)
        if callable(close):
            close()
        if not finals:
            raise ConfigError(f"{item}: no recorded episodes")
        results.append(score_folds(name, finals, ideals))
    return results



def fold_table(results: Iterable[FoldEvaluation]) -> str:
    """The Markdown table of fold evaluations: against the ideal fold, then the simulated one."""
    lines = ["| run | episodes | success (mask IoU > 0.8, ideal) | mask IoU (ideal) "
             "| particle success (ideal) | particle distance (m, ideal) "
             "| simulated target: fold success | distance (m) | aligned: fold success "
             "| aligned: distance (m) | reachable targets |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        cells = ["-" if i is None else f"{i.mean:.2f} [{i.low:.2f}, {i.high:.2f}]" if share else
                 f"{i.mean:.3f} [{i.low:.3f}, {i.high:.3f}]"
                 for i, share in ((r.ideal_success, True), (r.ideal_iou, True),
                                  (r.ideal_particle_success, True), (r.ideal_distance_m, False),
                                  (r.success, True), (r.distance_m, False), (r.aligned_success, True),
                                  (r.aligned_distance_m, False))]
        lines.append(f"| {r.name} | {r.episodes} | {' | '.join(cells)} | {r.reachable_targets} |")
    return "\n".join(lines)
