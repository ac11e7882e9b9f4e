"""Keypoint distance (KD): how far named keypoints are from their canonical targets.

A one-colour garment that lies face down looks, from above, like its mirror image: its left
keypoints sit where the target's right ones are. :func:`keypoint_symmetries` finds the
assignments under which a target looks the same (the reflections of its flat layout that map
its keypoints onto keypoints and its outline onto itself), and
:func:`symmetric_keypoint_distance` is the KD of the best of them: what a camera can judge.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

__all__ = [
    "SYMMETRY_TOLERANCE_M",
    "common_keypoints",
    "keypoint_distance",
    "keypoint_distance_sum",
    "keypoint_symmetries",
    "symmetric_keypoint_distance",
]

SYMMETRY_TOLERANCE_M = 0.015
"""How far a reflected keypoint or outline particle may land from its image, metres (about half a
mesh cell's diagonal at the default 2 cm resolution, where keypoints are particle-group means)."""
_REFLECTIONS = ((-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0))  # x, y, both (a half turn)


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


def _layout_maps_onto_itself(points: np.ndarray, mirrored: np.ndarray, tolerance_m: float) -> bool:
    """Whether every mirrored (N, 2) point lies within about ``tolerance_m`` of some point."""
    cell = np.floor(points / tolerance_m).astype(np.int64)
    lo = cell.min(0) - 2
    span = cell.max(0) - lo + 3
    occupied = np.unique((cell[:, 0] - lo[0]) * span[1] + (cell[:, 1] - lo[1]))
    near = np.floor(mirrored / tolerance_m).astype(np.int64) - lo
    if (near < 1).any() or (near >= span - 1).any():
        return False
    hit = np.zeros(len(mirrored), bool)
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            hit |= np.isin((near[:, 0] + dx) * span[1] + near[:, 1] + dy, occupied)
    return bool(hit.all())


def keypoint_symmetries(target: Mapping[str, np.ndarray], outline: np.ndarray | None = None, *,
                        tolerance_m: float = SYMMETRY_TOLERANCE_M) -> tuple[dict[str, str], ...]:
    """The keypoint assignments under which a flat target looks the same from above.

    The identity first, then each reflection of the table plane (x -> -x, y -> -y, and both:
    a half turn) about the keypoints' centroid under which every keypoint lands within
    ``tolerance_m`` of a distinct keypoint and, when ``outline`` is given, every particle of
    the flat pose within about ``tolerance_m`` of a particle. A shirt has its left-right
    mirror; a towel all three; a garment without symmetry only the identity.

    Args:
        target: Keypoint name -> (2,) or (3,) target position, metres (the canonical pose).
        outline: (N, 2+) particle positions of the same pose, metres, or None.
        tolerance_m: Matching distance, metres.

    Returns:
        Name -> the target name each keypoint is compared with, one mapping per symmetry.

    """
    names = sorted(target)
    points = np.stack([np.asarray(target[n], np.float64)[:2] for n in names])
    centre = points.mean(0)
    found = [{n: n for n in names}]
    for sx, sy in _REFLECTIONS:
        scale = np.array([sx, sy])
        mirrored = centre + (points - centre) * scale
        gaps = np.linalg.norm(mirrored[:, None] - points[None], axis=2)
        image = gaps.argmin(1)
        if (gaps[np.arange(len(names)), image] > tolerance_m).any() or len(set(image)) < len(names):
            continue
        if outline is not None:
            flat = np.asarray(outline, np.float64)[:, :2]
            if not _layout_maps_onto_itself(flat, centre + (flat - centre) * scale, tolerance_m):
                continue
        assignment = {n: names[j] for n, j in zip(names, image, strict=True)}
        if assignment not in found:
            found.append(assignment)
    return tuple(found)


def symmetric_keypoint_distance(current: Mapping[str, np.ndarray], target: Mapping[str, np.ndarray],
                                symmetries: Sequence[Mapping[str, str]]) -> float:
    """The smallest mean keypoint distance over ``symmetries`` (:func:`keypoint_symmetries`).

    Keypoint ``n`` is compared with target ``assignment[n]``; units as the inputs (metres for
    world keypoints). With only the identity this is :func:`keypoint_distance`.
    """
    best = math.inf
    for assignment in symmetries or ({n: n for n in target},):
        mapped = {n: target[m] for n, m in assignment.items()}
        best = min(best, keypoint_distance(current, mapped))
    return best
