"""Which row a run fills, read from its resolved ``config.yaml`` alone.

- ``policy.name == unfold_fold``: a fold row, ``fold_<task.category>_<condition>`` with the
  condition from ``task.flat`` with ``policy.max_unfold_steps == 0`` (flat) or not
  (pipeline) and ``policy.keypoints`` (unset or ``privileged``: ground truth; else detected),
  with ``_pickers`` on the picker rig (``sim.rig: pickers``).
- APS-Net (``policy.name == apsnet``) with one primitive: ``pp`` or ``sfling``; with both, the
  ablation its settings make (``keypoint_reward: false`` or a keypoint weight
  ``1 - alpha - beta`` of 0: ``apsnet_no_kpr``; ``iou_reward: false`` or ``beta`` 0:
  ``apsnet_no_iou``; ``aom: false``: ``apsnet_no_aom``), else its weights (``alpha 0.2, beta
  0.4``: ``apsnet``, or ``apsnet_pants`` / ``apsnet_skirt`` by category; another cell of the
  Table 3 grid: ``a04_b02`` ...).
- Any other policy: the row of its name (``flingbot``, ``cloth_funnels``, ``random``,
  ``scripted``).

Every row but the per-category and fold ones needs ``task.category: long_sleeve``. Anything
else is no row (None): the user names it (``NAME=RUN_DIR``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from garmentfw.report.folds import fold_key
from garmentfw.rewards import CIKRewardConfig
from garmentfw_repro.rows import CATEGORIES, PICKERS, ROWS

__all__ = ["row_of"]

_DEFAULT_WEIGHTS = (CIKRewardConfig.alpha, CIKRewardConfig.beta)
_GRID = {(0.2, 0.2): "a02_b02", (0.4, 0.2): "a04_b02", (0.4, 0.4): "a04_b04", (0.6, 0.2): "a06_b02"}


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, abs_tol=1e-6)


def _fold_row(config: Mapping[str, Any], category: str) -> str | None:
    policy, task = config.get("policy") or {}, config.get("task") or {}
    flat = bool(task.get("flat")) and policy.get("max_unfold_steps") == 0
    keypoints = policy.get("keypoints")
    name = keypoints.get("name") if isinstance(keypoints, Mapping) else keypoints
    ground_truth = name in (None, "", "privileged")
    if flat:
        condition = "gt_flat" if ground_truth else "detected_flat"
    else:
        condition = "pipeline_gt" if ground_truth else "pipeline"
    if str((config.get("sim") or {}).get("rig", "ur5")) == "pickers":
        condition += PICKERS
    key = fold_key(category, condition)
    return key if category in CATEGORIES and key in ROWS else None


def _apsnet_row(policy: Mapping[str, Any], category: str) -> str | None:
    primitives = sorted(policy.get("primitives") or ("fling", "pick_place"))
    if primitives == ["pick_place"]:
        return "pp" if category == "long_sleeve" else None
    if primitives == ["fling"]:
        return "sfling" if category == "long_sleeve" else None
    alpha = float(policy.get("alpha", _DEFAULT_WEIGHTS[0]))
    beta = float(policy.get("beta", _DEFAULT_WEIGHTS[1]))
    ablations = []
    if not policy.get("keypoint_reward", True) or _close(1.0 - alpha - beta, 0.0):
        ablations.append("apsnet_no_kpr")
    if not policy.get("iou_reward", True) or _close(beta, 0.0):
        ablations.append("apsnet_no_iou")
    if not policy.get("aom", True):
        ablations.append("apsnet_no_aom")
    if ablations:
        return ablations[0] if len(ablations) == 1 and category == "long_sleeve" else None
    if _close(alpha, _DEFAULT_WEIGHTS[0]) and _close(beta, _DEFAULT_WEIGHTS[1]):
        return "apsnet" if category == "long_sleeve" else f"apsnet_{category}"
    cell = next((key for (a, b), key in _GRID.items() if _close(a, alpha) and _close(b, beta)), None)
    return cell if category == "long_sleeve" else None


def row_of(config: Mapping[str, Any]) -> str | None:
    """The row key the run of ``config`` (a resolved run config as a mapping) fills, or None."""
    policy = config.get("policy") or {}
    category = str((config.get("task") or {}).get("category") or "")
    name = policy.get("name")
    if name == "unfold_fold":
        return _fold_row(config, category)
    if name == "apsnet":
        key = _apsnet_row(policy, category)
    else:
        key = str(name) if category == "long_sleeve" else None
    return key if key in ROWS else None
