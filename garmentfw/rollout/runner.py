"""Runs a composed recipe: builds the components, runs the episodes, writes the run directory.

A run directory holds ``config.yaml`` (resolved), ``run.json`` (seed, versions, git revision),
``metrics.json`` (final-step results, per-step curves, best-of-episode labelled apart), the
recorded episodes under ``episodes/`` and before/after pictures under ``snapshots/``.
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from garmentfw.config import build
from garmentfw.core import Policy, Primitive, Simulator, TaskSampler, seeded_rng
from garmentfw.registry import ComponentKind
from garmentfw.rollout.episode import EpisodeResult, run_episode
from garmentfw.rollout.provenance import git_revision, versions
from garmentfw.rollout.snapshots import SnapshotSink
from garmentfw.types import EpisodeMeta, PrimitiveKind

__all__ = ["run_recipe", "summarize"]

NONE = "none"


def _optional(kind: ComponentKind, node: Any) -> Any:
    if node is None or (isinstance(node, Mapping) and node.get("name") in (None, NONE)):
        return None
    return build(kind, node)


def _primitives(nodes: Mapping[str, Any]) -> dict[PrimitiveKind, Primitive]:
    built: dict[PrimitiveKind, Primitive] = {}
    for node in nodes.values():
        primitive = build(ComponentKind.PRIMITIVE, node)
        built[PrimitiveKind(primitive.kind)] = primitive
    return built


def run_recipe(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Run every episode of a composed recipe into ``run_dir``; returns the metrics summary."""
    run_dir.mkdir(parents=True, exist_ok=True)
    resolved = {str(k): v for k, v in dict(OmegaConf.to_container(cfg, resolve=True)).items()}  # type: ignore[arg-type]
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    library_versions, revision = versions(), git_revision()
    provenance = {"seed": int(cfg.seed), "versions": library_versions, "git_revision": revision}
    (run_dir / "run.json").write_text(json.dumps(provenance, indent=2))

    sampler: TaskSampler = build(ComponentKind.TASK_SAMPLER, cfg.task)
    sim: Simulator = build(ComponentKind.SIMULATOR, cfg.sim)
    policy: Policy = build(ComponentKind.POLICY, cfg.policy)
    primitives = _primitives(cfg.primitives)
    metrics = [build(ComponentKind.METRIC, {"name": name}) for name in cfg.metrics]
    reward = _optional(ComponentKind.REWARD, cfg.reward)
    recorder = _optional(ComponentKind.SINK, cfg.recorder)
    sink = SnapshotSink(recorder, run_dir / "snapshots") if cfg.snapshots else recorder

    results: list[EpisodeResult] = []
    try:
        for index in tqdm(range(int(cfg.episodes)), desc="episodes", unit="ep", disable=None):
            task = sampler.sample(seeded_rng(int(cfg.seed), index))
            meta = EpisodeMeta(
                episode_id=f"episode_{index:04d}", task=task,
                seed=int(seeded_rng(int(cfg.seed), index, 1).integers(2**31)),
                config=resolved, versions=library_versions, git_revision=revision,
            )
            results.append(run_episode(
                sim=sim, policy=policy, primitives=primitives, meta=meta, metrics=metrics,
                reward=reward, sink=sink, episode_dir=run_dir / "episodes",
                max_steps=int(cfg.max_steps), dense=bool(cfg.dense),
            ))
    finally:
        sim.close()
        finish = getattr(recorder, "finish", None)  # run-level sinks (a dataset) close here
        if callable(finish):
            finish()
    summary = summarize(results)
    (run_dir / "metrics.json").write_text(json.dumps(summary, indent=2))
    return summary


def summarize(results: Sequence[EpisodeResult]) -> dict[str, Any]:
    """Per-episode records plus the mean and standard deviation of each final metric.

    Final-step values are the result; ``best_of_episode`` (the best state reached within an
    episode, as Cloth Funnels reports) is a separate, labelled column.
    """
    episodes: list[dict[str, Any]] = []
    for r in results:
        final = dict(r.step_metrics[-1]) if r.step_metrics else dict(r.initial_metrics)
        best = {k: max([r.initial_metrics.get(k, -np.inf)] + [m[k] for m in r.step_metrics])
                for k in final}
        episodes.append({
            "episode_id": r.meta.episode_id, "task_id": r.meta.task.task_id, "seed": r.meta.seed,
            "initial": dict(r.initial_metrics), "final": final, "best_of_episode": best,
            "per_step": [dict(m) for m in r.step_metrics], "rewards": list(r.rewards),
            "primitives": list(r.primitives), "wall_time_s": r.wall_time_s,
            "recording": r.recording,
        })
    keys = sorted({k for e in episodes for k in e["final"]})

    def stats(column: str, key: str) -> dict[str, float]:
        values = [e[column][key] for e in episodes if key in e[column]]
        std = statistics.pstdev(values) if len(values) > 1 else 0.0
        return {"mean": float(np.mean(values)), "std": float(std), "n": len(values)}

    return {
        "episodes": episodes,
        "final": {k: stats("final", k) for k in keys},
        "best_of_episode": {k: stats("best_of_episode", k) for k in keys},
    }
