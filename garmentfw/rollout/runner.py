"""Runs a composed recipe: plans the episodes, runs them (here or on workers), writes the run.

A run directory holds ``config.yaml`` (resolved), ``run.json`` (seed, versions, git revision,
the task ids run, and the status), ``metrics.json`` (:mod:`garmentfw.rollout.summary`), the
recorded episodes under ``episodes/`` and before/after pictures under ``snapshots/``.

An ordered task set (a :class:`garmentfw.core.TaskSet`, e.g. ``task=stored``) is evaluated
task by task in its order, each task once: ``episodes`` runs a prefix (None: all of them).
A sampled task source draws the task of episode ``i`` from the stream ``(seed, i)``. Either
way episode ``i`` is the same wherever it runs, so ``num_workers`` changes no number.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from garmentfw.config import build
from garmentfw.config.checks import NONE
from garmentfw.config.schema import OnDiverge
from garmentfw.core import (
    EpisodeSink,
    Policy,
    Primitive,
    Reward,
    RunSink,
    Simulator,
    TaskSampler,
    TaskSet,
    seeded_rng,
)
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind
from garmentfw.rollout.episode import EpisodeResult, Success, run_episode
from garmentfw.rollout.provenance import git_revision, versions
from garmentfw.rollout.rundir import mark_failed, mark_finished, prepare_run_dir, write_status
from garmentfw.rollout.snapshots import SnapshotSink
from garmentfw.rollout.summary import directions_of, summarize
from garmentfw.types import Direction, EpisodeMeta, PrimitiveKind, TaskSpec

__all__ = ["EpisodeRunner", "plan_tasks", "run_recipe", "success_condition"]



def _or_none(node: Any) -> Any:
    """A component node, or the ``none`` component's when the recipe leaves the group empty."""
    return {"name": NONE} if node is None else node


def _primitives(nodes: Mapping[str, Any]) -> dict[PrimitiveKind, Primitive]:
    built: dict[PrimitiveKind, Primitive] = {}
    for node in nodes.values():
        primitive = build(ComponentKind.PRIMITIVE, node)
        built[PrimitiveKind(primitive.kind)] = primitive
    return built


def plan_tasks(sampler: TaskSampler, seed: int, episodes: int | None) -> list[TaskSpec]:
    """The task of every episode: a task set's first ``episodes`` in order, else sampled.

    Raises:
        ConfigError: More episodes than an ordered set holds.

    """
    if isinstance(sampler, TaskSet) and len(sampler) > 0:
        size = len(sampler)
        count = size if episodes is None else episodes
        if count > size:
            raise ConfigError(f"episodes = {count} exceeds the task set's {size} tasks; an "
                              f"evaluation runs each task once: use episodes <= {size} "
                              "(or episodes=null for all)")
        return [sampler[i] for i in range(count)]
    return [sampler.sample(seeded_rng(seed, i)) for i in range(1 if episodes is None else episodes)]


class EpisodeRunner:
    """The components of a recipe, built once, running episodes by index into ``run_dir``."""

    def __init__(self, resolved: Mapping[str, Any], run_dir: Path) -> None:
        """Build the simulator, policy, primitives, metrics, reward and sinks of ``resolved``."""
        cfg = OmegaConf.create(dict(resolved))
        self.run_dir = run_dir
        self.resolved = dict(resolved)
        self.max_steps, self.dense = int(cfg.max_steps), bool(cfg.dense)
        # a member, its name or its value: OnDiverge[...] finds each (types.ByValue)
        self.stop_on_divergence = OnDiverge[str(cfg.get("on_diverge", OnDiverge.ERROR))] is OnDiverge.STOP
        self.sim: Simulator = build(ComponentKind.SIMULATOR, cfg.sim)
        self.policy: Policy = build(ComponentKind.POLICY, cfg.policy)
        self.primitives = _primitives(cfg.primitives)
        self.metrics = [build(ComponentKind.METRIC, {"name": name}) for name in cfg.metrics]
        self.directions = directions_of(self.metrics)
        self.success = success_condition(cfg.success, self.directions)
        self.reward: Reward = build(ComponentKind.REWARD, _or_none(cfg.reward))
        self.recorder: EpisodeSink = build(ComponentKind.SINK, _or_none(cfg.recorder))
        self.sink = (SnapshotSink(self.recorder, run_dir / "snapshots") if cfg.snapshots
                     else self.recorder)
        self.versions, self.revision = versions(), git_revision()

    def run(self, index: int, task: TaskSpec, seed: int, *,
            sink: EpisodeSink | None = None) -> EpisodeResult:
        """Episode ``index`` of the run on ``task``, seeded from the run ``seed``.

        ``sink`` receives the episode instead of the run's recorder (e.g. one that keeps the
        steps and forwards them to :attr:`sink`, or not).
        """
        meta = EpisodeMeta(
            episode_id=f"episode_{index:04d}", task=task,
            seed=int(seeded_rng(seed, index, 1).integers(2**31)),
            config=self.resolved, versions=self.versions, git_revision=self.revision,
        )
        return run_episode(
            sim=self.sim, policy=self.policy, primitives=self.primitives, meta=meta,
            metrics=self.metrics, reward=self.reward, sink=sink or self.sink,
            episode_dir=self.run_dir / "episodes", max_steps=self.max_steps, dense=self.dense,
            success=self.success, stop_on_divergence=self.stop_on_divergence,
        )

    def close(self) -> None:
        """Close the simulator and finish a run-level sink (:class:`garmentfw.core.RunSink`)."""
        self.sim.close()
        if isinstance(self.recorder, RunSink):
            self.recorder.finish()


def success_condition(node: Any, directions: Mapping[str, Direction]) -> Success | None:
    """The success condition of a recipe's ``success`` node (None when it names no metric).

    Raises:
        ConfigError: The metric is not one of ``directions`` (the metrics' keys).

    """
    if node is None or not node.metric:
        return None
    if node.metric not in directions:
        known = ", ".join(sorted(directions)) or "none"
        raise ConfigError(f"success.metric = '{node.metric}' is not measured by the recipe's "
                          f"metrics (they give: {known}); name one of them or set success.metric=''")
    return Success(str(node.metric), float(node.threshold), directions[node.metric])


def run_recipe(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Run every episode of a composed recipe into ``run_dir``; returns the metrics summary.

    The run's ``run.json`` says ``running`` while it runs, then ``finished`` or ``failed``
    (with the one-line error); nothing recorded before a failure is removed.
    """
    prepare_run_dir(run_dir)
    resolved = {str(k): v for k, v in dict(OmegaConf.to_container(cfg, resolve=True)).items()}  # type: ignore[arg-type]
    seed, workers = int(cfg.seed), int(cfg.num_workers)
    provenance: dict[str, Any] = {"seed": seed, "versions": versions(),
                                  "git_revision": git_revision(), "num_workers": workers}
    write_status(run_dir, provenance, "running")
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    try:
        sampler: TaskSampler = build(ComponentKind.TASK_SAMPLER, cfg.task)
        tasks = plan_tasks(sampler, seed, None if cfg.episodes is None else int(cfg.episodes))
        provenance["task_ids"] = [t.task_id for t in tasks]
        write_status(run_dir, provenance, "running")
        if workers > 1:
            from garmentfw.rollout.workers import run_on_workers

            results, directions = run_on_workers(resolved, run_dir, tasks, seed, workers,
                                                 address=str(cfg.ray_address))
        else:
            results, directions = _run_here(resolved, run_dir, tasks, seed)
        summary = summarize(results, directions, seed=seed)
        (run_dir / "metrics.json").write_text(json.dumps(summary, indent=2))
    except BaseException as error:
        mark_failed(run_dir, provenance, error)
        raise
    mark_finished(run_dir, provenance)
    return summary


def _run_here(resolved: Mapping[str, Any], run_dir: Path, tasks: list[TaskSpec],
              seed: int) -> tuple[list[EpisodeResult], dict[str, Direction]]:
    runner = EpisodeRunner(resolved, run_dir)
    try:
        results = [runner.run(i, task, seed)
                   for i, task in enumerate(tqdm(tasks, desc="episodes", unit="ep", disable=None))]
    finally:
        runner.close()
    return results, dict(runner.directions)
