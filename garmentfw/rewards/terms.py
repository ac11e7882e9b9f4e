"""Reward terms of one state: ``R_C``, ``R_I`` and the normalised ``R_K``.

- ``r_c = C / C_max``: mask coverage (:func:`garmentfw.metrics.coverage`), dimensionless.
- ``r_i``: IoU with the canonical target mask, in [0, 1].
- ``r_k = -mean_i ||p_i - p_sigma(i)*|| / L``: the paper's ``R_K = -sum_i ||p_i - p_i*||``
  divided by the number of keypoints (so 4- and 6-keypoint garments compare) and by a garment
  length ``L`` (``sqrt(flat area)`` by default, so the term is dimensionless and size
  independent), with each keypoint compared with its target under the best symmetric
  assignment ``sigma`` of the garment (the metric ``kd_sym``): a flat garment scores 0 face up
  and face down, which look the same from above. A keypoint off by one garment length scores
  -1; crumpled test piles score -0.5 to -1.3. ``keypoint_symmetry=False`` compares by name
  (``kd``, the paper's matching: a face-down flat long sleeve then scores -1.04).
- ``r_k_raw = -sum_i ||p_i - p_i*||``: the paper's term by name, metres, logged for reference.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np

from garmentfw.metrics import (
    CoverageMetric,
    IoUMetric,
    keypoint_distance_sum,
    keypoint_metrics,
    require_state,
    require_target,
)
from garmentfw.types import Observation, TaskSpec

__all__ = ["cik_terms", "keypoint_term", "numeric_terms", "weighted_cik"]

_COVERAGE, _IOU = CoverageMetric(), IoUMetric()


def keypoint_term(
    observation: Observation, *, length_m: float = 0.0, clip: bool = False, symmetric: bool = True
) -> tuple[float, float]:
    """Return ``(r_k, r_k_raw)`` of an observation (see the module docstring).

    ``r_k`` is minus the ``kd_sym`` (``symmetric``) or ``kd`` of the keypoint metric
    (:func:`garmentfw.metrics.keypoint_metrics`) over the garment length, clipped to [-1, 0]
    when ``clip``.
    """
    target, state = require_target(observation), require_state(observation)
    length = length_m if length_m > 0 else math.sqrt(target.flat_area_m2)
    r_k = 0.0 - keypoint_metrics(observation)["kd_sym" if symmetric else "kd"] / length
    if clip:
        r_k = max(r_k, -1.0)
    return r_k, -keypoint_distance_sum(state.keypoints, target.keypoints_world)


def weighted_cik(r_c: float, r_i: float, r_k: float, *, alpha: float, beta: float) -> float:
    """``R_CIK = alpha r_c + beta r_i + (1 - alpha - beta) r_k`` (dimensionless)."""
    return alpha * r_c + beta * r_i + (1.0 - alpha - beta) * r_k


def cik_terms(
    task: TaskSpec,
    observation: Observation,
    *,
    alpha: float,
    beta: float,
    keypoint_length_m: float = 0.0,
    clip_keypoint_term: bool = False,
    keypoint_symmetry: bool = True,
) -> dict[str, float]:
    """``r_c``, ``r_i``, ``r_k``, ``r_k_raw`` and ``r_cik`` of one state.

    ``r_c`` and ``r_i`` are the values of the ``coverage`` and ``iou`` metrics. The keypoint
    term is skipped (reported as 0) when its weight ``1 - alpha - beta`` is 0, so
    coverage/IoU-only ablations run without privileged keypoints.
    """
    terms = {
        "r_c": _COVERAGE(task, observation)["coverage"],
        "r_i": _IOU(task, observation)["iou"],
        "r_k": 0.0,
        "r_k_raw": 0.0,
    }
    gamma = 1.0 - alpha - beta
    if gamma != 0.0:
        terms["r_k"], terms["r_k_raw"] = keypoint_term(
            observation, length_m=keypoint_length_m, clip=clip_keypoint_term,
            symmetric=keypoint_symmetry,
        )
    terms["r_cik"] = weighted_cik(terms["r_c"], terms["r_i"], terms["r_k"], alpha=alpha, beta=beta)
    return terms


def numeric_terms(terms: Mapping[str, Any]) -> dict[str, float]:
    """The terms whose value is a real number (bools count as 0/1), as floats, sorted by name.

    What a learner stores and a dataset exports of :attr:`StepRecord.reward_terms`.
    """
    return {str(k): float(v) for k, v in sorted(terms.items(), key=lambda kv: str(kv[0]))
            if isinstance(v, numbers.Real | np.bool_)}
