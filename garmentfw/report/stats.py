"""The numbers of an evaluation run's row, read from its ``metrics.json``.

Coverage, IoU and keypoint distance are the run's own final-step means with their 95 %
percentile-bootstrap intervals (``metrics.json`` ``final``, as written by the run). ``R_CIK`` of
each episode's final state is ``alpha r_c + beta r_i + (1 - alpha - beta) r_k`` with ``r_k =
-kd_sym_norm`` (alpha 0.2, beta 0.4, as ``CIKReward``'s defaults, whatever weights the run
decided with; a run evaluated before ``kd_sym`` existed uses ``-kd_norm`` clipped to [-1, 0],
the reward of that time), its mean over the episodes with a percentile-bootstrap 95 % interval
(:func:`garmentfw.metrics.stats.mean_interval`, 10,000 resamplings, seed 0).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from garmentfw.metrics.stats import Interval, mean_interval
from garmentfw.rewards import CIKRewardConfig, weighted_cik

__all__ = ["ALPHA", "BETA", "EvalStats", "eval_stats", "per_step", "r_cik"]

ALPHA, BETA = CIKRewardConfig.alpha, CIKRewardConfig.beta
"""The paper's weights of R_CIK (coverage, IoU; the keypoint term gets the rest)."""

_LEVEL = 0.95


@dataclass(frozen=True)
class EvalStats:
    """A run's row: final-step means with 95 % intervals (None: the run has no such metric)."""

    episodes: int
    coverage: Interval | None
    """Final coverage (dimensionless)."""
    iou: Interval | None
    """Final IoU with the target mask (dimensionless)."""
    kd_m: Interval | None
    """Final mean keypoint distance by keypoint name (``kd``), metres."""
    kd_sym_m: Interval | None
    """Final symmetric keypoint distance (``kd_sym``: the face-down mirror allowed), metres."""
    r_cik: Interval | None
    """R_CIK of the final states (dimensionless)."""
    fling_share: float | None
    """Share of the run's steps that are flings, or None when it took none."""


def r_cik(final: Mapping[str, float]) -> float:
    """``R_CIK`` of a final state from its metrics (dimensionless)."""
    symmetric = "kd_sym_norm" in final
    r_k = -float(final["kd_sym_norm"]) if symmetric else max(-float(final["kd_norm"]), -1.0)
    return weighted_cik(float(final["coverage"]), float(final["iou"]), r_k, alpha=ALPHA, beta=BETA)


def _interval(entry: Mapping[str, Any] | None) -> Interval | None:
    if not entry:
        return None
    return Interval(mean=float(entry["mean"]), std=float(entry.get("std", 0.0)),
                    low=float(entry["low"]), high=float(entry["high"]), n=int(entry.get("n", 0)),
                    level=float(entry.get("level", _LEVEL)))


def eval_stats(summary: Mapping[str, Any]) -> EvalStats:
    """The row of a run from its ``metrics.json`` content."""
    episodes = summary.get("episodes", [])
    final = summary.get("final", {})
    finals = [e["final"] for e in episodes]
    cik = None
    if finals and all(k in f for f in finals for k in ("coverage", "iou", "kd_norm")):
        cik = mean_interval([r_cik(f) for f in finals], seed=0, level=_LEVEL)
    kinds = [kind for e in episodes for kind in e.get("primitives", [])]
    return EvalStats(episodes=len(episodes), coverage=_interval(final.get("coverage")),
                     iou=_interval(final.get("iou")), kd_m=_interval(final.get("kd")),
                     kd_sym_m=_interval(final.get("kd_sym")), r_cik=cik,
                     fling_share=kinds.count("fling") / len(kinds) if kinds else None)


def per_step(summary: Mapping[str, Any], key: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(step, mean, low, high) arrays of ``metrics.json`` ``per_step[key]`` (empty if absent)."""
    rows = summary.get("per_step", {}).get(key, [])
    columns = [np.array([float(r[name]) for r in rows]) for name in ("step", "mean", "low", "high")]
    return columns[0], columns[1], columns[2], columns[3]
