"""Keypoint distance (KD): how far named keypoints are from their canonical targets."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

__all__ = ["common_keypoints", "keypoint_distance", "keypoint_distance_sum"]


def common_keypoints(
    current: Mapping[str, np.ndarray], target: Mapping[str, np.ndarray]
) -> list[str]:
    """Sorted names present in both mappings; raises when there are none."""
    names = sorted(set(current) & set(target))
    if not names:
        raise ValueError(
            f"no keypoint is named in both the state ({sorted(current)}) and the target "
            f"({sorted(target)}); check the garment template's keypoint names"
        )
    return names


def _distances(current: Mapping[str, np.ndarray], target: Mapping[str, np.ndarray]) -> np.ndarray:
    names = common_keypoints(current, target)
    a = np.stack([np.asarray(current[n], np.float64) for n in names])
    b = np.stack([np.asarray(target[n], np.float64) for n in names])
    if a.shape != b.shape:
        raise ValueError(f"keypoints {a.shape} and targets {b.shape} differ in dimension")
    return np.linalg.norm(a - b, axis=1)


def keypoint_distance(current: Mapping[str, np.ndarray], target: Mapping[str, np.ndarray]) -> float:
    """Mean distance of each keypoint to its target (KD), in the unit of the inputs.

    With world keypoints (``PrivilegedState.keypoints``, ``GarmentTarget.keypoints_world``) KD
    is in metres (3-D); with pixels (``keypoints_pixel``) it is in pixels. Only names present in
    both mappings count.
    """
    return float(_distances(current, target).mean())


def keypoint_distance_sum(
    current: Mapping[str, np.ndarray], target: Mapping[str, np.ndarray]
) -> float:
    """Sum of the keypoint distances, ``sum_i ||p_i - p_i*||`` (APS-Net's ``-R_K``)."""
    return float(_distances(current, target).sum())
