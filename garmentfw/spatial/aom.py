"""Action Optimized Module (APS-Net): snap fling grasps to the shoulder keypoints when close.

For predicted grasps ``P1, P2`` and shoulder keypoints ``K1, K2`` (observation pixels) the two
pairings have total distances ``D1 = d(P1, K1) + d(P2, K2)`` and ``D2 = d(P1, K2) + d(P2, K1)``.
Take the pairing with the smaller total; if both of its distances are below ``delta`` (5 px in
the paper) each grasp is replaced by its paired keypoint, otherwise both are kept.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

__all__ = ["AOM_THRESHOLD_PX", "optimize_fling_points", "shoulder_keypoints"]

AOM_THRESHOLD_PX = 5.0
"""The paper's ``delta``, pixels of the observation image."""


def optimize_fling_points(
    points_px: np.ndarray, keypoints_px: np.ndarray, *, threshold_px: float = AOM_THRESHOLD_PX
) -> tuple[np.ndarray, bool]:
    """Apply the AOM to two fling grasps.

    Args:
        points_px: (2, 2) predicted grasps ``P1, P2`` (row, col), pixels.
        keypoints_px: (2, 2) shoulder keypoints ``K1, K2`` (row, col), pixels.
        threshold_px: ``delta``; both distances of the better pairing must be strictly below it.

    Returns:
        The (2, 2) grasps (``P_i`` replaced by its paired keypoint, or unchanged) and whether
        they were replaced.

    """
    p = np.asarray(points_px, dtype=np.float64).reshape(2, 2)
    key = np.asarray(keypoints_px, dtype=np.float64).reshape(2, 2)
    d = np.linalg.norm(p[:, None, :] - key[None, :, :], axis=-1)  # d[i, j] = d(P_i, K_j)
    straight, crossed = d[0, 0] + d[1, 1], d[0, 1] + d[1, 0]
    order = [0, 1] if straight <= crossed else [1, 0]
    distances = d[[0, 1], order]
    if bool(np.all(distances < threshold_px)):
        return key[order].copy(), True
    return p.copy(), False


def shoulder_keypoints(keypoints: Mapping[str, np.ndarray]) -> np.ndarray | None:
    """(2, 2) ``[left, right]`` shoulder keypoints from a name -> point mapping, or None.

    Names containing ``shoulder`` are used; ``left`` sorts first.
    """
    names = sorted((n for n in keypoints if "shoulder" in n.lower()), key=lambda n: "left" not in n)
    if len(names) != 2:
        return None
    return np.stack([np.asarray(keypoints[n], dtype=np.float64)[:2] for n in names])
