"""``metrics.json``: per-episode records and their summaries over the episodes.

Fields of the summary:

- ``episodes``: per episode its task id, seed, initial and final metrics, best of episode,
  per-step metrics, rewards, primitives, reachability, ``steps``, ``terminated``,
  ``truncated`` and ``coverage_0.9_step`` (the first step after which coverage >= 0.9, 0 if
  it started there, null if never);
- ``final``: per metric the mean over episodes of the final-step value with its standard
  deviation and the 95 % percentile-bootstrap interval of the mean (10,000 resamplings
  seeded by the run seed), the reported result;
- ``best_of_episode``: the same for the best state of each episode in the metric's declared
  direction (the best-step figure Cloth Funnels reports, labelled apart);
- ``per_step``: per metric and step k (0 = initial) the mean and interval over all episodes;
  an episode that terminated early keeps its final value for the later steps;
- ``coverage_0.9``: the share of episodes that reached coverage 0.9 and the mean step they
  reached it at;
- ``directions``: metric -> ``higher`` or ``lower`` (better).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from garmentfw.core import Metric
from garmentfw.errors import ConfigError
from garmentfw.metrics.stats import mean_interval
from garmentfw.rollout.episode import EpisodeResult
from garmentfw.types import Direction

__all__ = ["REACHED_COVERAGE", "directions_of", "summarize"]

REACHED_COVERAGE = 0.9
"""Coverage whose first step is recorded per episode (``coverage_0.9_step``)."""
_REACHED_KEY = f"coverage_{REACHED_COVERAGE}"


def directions_of(metrics: Sequence[Metric]) -> dict[str, Direction]:
    """Metric key -> direction, merged over ``metrics``.

    Raises:
        ConfigError: A metric declares no ``directions``.

    """
    merged: dict[str, Direction] = {}
    for metric in metrics:
        declared = getattr(metric, "directions", None)
        if not isinstance(declared, Mapping):
            raise ConfigError(f"metric {type(metric).__name__} declares no `directions` "
                              "(metric key -> garmentfw.types.Direction); add it to the class")
        merged.update({str(k): Direction(v) for k, v in declared.items()})
    return merged


def _reached_step(result: EpisodeResult) -> int | None:
    curve = [result.initial_metrics, *result.step_metrics]
    for k, values in enumerate(curve):
        if values.get("coverage", -1.0) >= REACHED_COVERAGE:
            return k
    return None


def _episode(r: EpisodeResult, directions: Mapping[str, Direction]) -> dict[str, Any]:
    final = dict(r.step_metrics[-1]) if r.step_metrics else dict(r.initial_metrics)
    states = [r.initial_metrics, *r.step_metrics]
    best = {k: directions[k].best([s[k] for s in states if k in s])
            for k in final if k in directions}
    return {
        "episode_id": r.meta.episode_id, "task_id": r.meta.task.task_id, "seed": r.meta.seed,
        "initial": dict(r.initial_metrics), "final": final, "best_of_episode": best,
        "per_step": [dict(m) for m in r.step_metrics], "rewards": list(r.rewards),
        "primitives": list(r.primitives), "reachable": list(r.reachable),
        "steps": len(r.step_metrics), "terminated": r.terminated,
        "truncated": not r.terminated and bool(r.step_metrics), "stopped": r.stopped,
        f"{_REACHED_KEY}_step": _reached_step(r), "wall_time_s": r.wall_time_s,
        "recording": r.recording,
    }


def _curves(results: Sequence[EpisodeResult], keys: Sequence[str], seed: int) -> dict[str, Any]:
    length = 1 + max((len(r.step_metrics) for r in results), default=0)
    curves: dict[str, Any] = {}
    for key in keys:
        rows = []
        for k in range(length):
            values = []
            for r in results:
                states = [r.initial_metrics, *r.step_metrics]
                state = states[min(k, len(states) - 1)]
                if key in state:
                    values.append(state[key])
            if values:
                rows.append({"step": k, **mean_interval(values, seed=seed).as_dict()})
        curves[key] = rows
    return curves


def summarize(results: Sequence[EpisodeResult], directions: Mapping[str, Direction], *,
              seed: int = 0) -> dict[str, Any]:
    """The ``metrics.json`` content of ``results`` (see the module docstring)."""
    episodes = [_episode(r, directions) for r in results]
    keys = sorted({k for e in episodes for k in e["final"]})

    def stats(column: str, key: str) -> dict[str, float | int]:
        values = [e[column][key] for e in episodes if key in e[column]]
        return mean_interval(values, seed=seed).as_dict()

    reached = [e[f"{_REACHED_KEY}_step"] for e in episodes]
    hits = [s for s in reached if s is not None]
    return {
        "episodes": episodes,
        "task_ids": [e["task_id"] for e in episodes],
        "final": {k: stats("final", k) for k in keys},
        "best_of_episode": {k: stats("best_of_episode", k) for k in keys if k in directions},
        "per_step": _curves(results, keys, seed),
        _REACHED_KEY: {"share": len(hits) / len(episodes) if episodes else 0.0,
                       "mean_step": sum(hits) / len(hits) if hits else None, "n": len(episodes)},
        "directions": {k: str(directions[k]) for k in keys if k in directions},
    }
