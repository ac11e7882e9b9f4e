"""Particle metrics: grid coverage, mean particle distance, deformable distance.

FlingBot's camera-independent coverage, the mean particle distance of APS-Net's folding success
and Cloth Funnels' deformable distance. All positions are (N, 3) world points in metres, with
particle ``i`` the same material point in the current and the target state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "Alignment",
    "DeformableDistance",
    "deformable_distance",
    "particle_coverage",
    "aligned_particle_distance",
    "particle_distance",
    "particle_grid_area_m2",
    "particle_symmetries",
    "rigid_align_2d",
    "symmetric_alignment",
]


def particle_grid_area_m2(
    positions: np.ndarray, *, particle_radius_m: float = 0.01, grid_size: int = 100
) -> float:
    """Area covered by the particles seen from above, on a grid over their bounding box (m^2).

    As FlingBot (after SoftGym) computes it, independent of any camera: the horizontal bounding
    box is split into ``grid_size`` x ``grid_size`` cells and every particle marks the cells its
    ``particle_radius_m`` square overlaps (bounds rounded to the nearest cell edge). Unlike
    FlingBot the box is padded by the radius, so a lone particle covers its square and a flat
    grid of spacing ``2 r`` covers exactly its extent. The grid follows the box, so a rotated
    state is measured on different cells (a few percent of difference).
    """
    xy = np.asarray(positions, dtype=np.float64)[:, :2]
    if len(xy) == 0:
        return 0.0
    low, high = xy.min(0) - particle_radius_m, xy.max(0) + particle_radius_m
    span = np.maximum((high - low) / grid_size, 1e-12)  # cell size along x and y
    offset = xy - low
    start = np.clip(np.round((offset - particle_radius_m) / span).astype(int), 0, grid_size)
    stop = np.clip(np.round((offset + particle_radius_m) / span).astype(int), 0, grid_size)
    grid = np.zeros((grid_size, grid_size), bool)
    width = int((stop - start).max(initial=0))
    for dx in range(width):
        for dy in range(width):
            ix, iy = start[:, 0] + dx, start[:, 1] + dy
            use = (ix < stop[:, 0]) & (iy < stop[:, 1])
            grid[ix[use], iy[use]] = True
    return float(grid.sum() * span[0] * span[1])


def particle_coverage(
    positions: np.ndarray,
    target_positions: np.ndarray,
    *,
    particle_radius_m: float = 0.01,
    grid_size: int = 100,
) -> float:
    """Camera-independent coverage: grid area of the particles / grid area of the flat target.

    Both areas come from :func:`particle_grid_area_m2`, so the flat target scores exactly 1.
    """
    flat = particle_grid_area_m2(
        target_positions, particle_radius_m=particle_radius_m, grid_size=grid_size
    )
    if flat <= 0:
        raise ValueError("the target particles cover no area")
    current = particle_grid_area_m2(
        positions, particle_radius_m=particle_radius_m, grid_size=grid_size
    )
    return current / flat


def _check_pair(positions: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a, b = np.asarray(positions, np.float64), np.asarray(target, np.float64)
    if a.shape != b.shape or a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"particle arrays must both be (N, 3), got {a.shape} and {b.shape}")
    return a, b


def particle_distance(positions: np.ndarray, target_positions: np.ndarray) -> float:
    """Mean Euclidean distance of each particle to its target position, metres.

    APS-Net's folding success is a mean distance below 0.03 m.
    """
    a, b = _check_pair(positions, target_positions)
    return float(np.linalg.norm(a - b, axis=1).mean())


def aligned_particle_distance(positions: np.ndarray, target_positions: np.ndarray) -> float:
    """Mean particle distance, metres, after the best table-plane rigid motion of ``positions``.

    The motion lays ``positions`` onto ``target_positions`` in x, y (heights kept): the
    least-squares one (:func:`rigid_align_2d`) or none, whichever leaves the smaller mean
    distance, so the result is never above :func:`particle_distance`. A fold is judged
    wherever on the table, and however turned, the garment lies.
    """
    a, b = _check_pair(positions, target_positions)
    rotation, shift = rigid_align_2d(a[:, :2], b[:, :2])
    moved = np.column_stack([a[:, :2] @ rotation.T + shift, a[:, 2]])
    return min(float(np.linalg.norm(moved - b, axis=1).mean()), particle_distance(a, b))


def rigid_align_2d(
    source_xy: np.ndarray, target_xy: np.ndarray, *, weights: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares rotation ``R`` (2x2, det +1) and translation ``t`` with ``R s + t ~ t_i``.

    Kabsch on (N, 2) point pairs; ``weights`` (N,) selects or weighs pairs.
    """
    w = np.ones(len(source_xy)) if weights is None else np.asarray(weights, np.float64)
    if w.sum() <= 0:
        w = np.ones(len(source_xy))
    w = w / w.sum()
    mu_s, mu_t = w @ source_xy, w @ target_xy
    h = ((source_xy - mu_s) * w[:, None]).T @ (target_xy - mu_t)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.T @ u.T)) or 1.0
    rotation = vt.T @ np.diag([1.0, d]) @ u.T
    return rotation, mu_t - rotation @ mu_s


def particle_symmetries(flat_positions: np.ndarray, *, tolerance_m: float = 0.015
                        ) -> tuple[np.ndarray, ...]:
    """The particle relabellings under which a flat garment looks the same from above.

    The identity first, then each reflection of the table plane about the particles' centroid
    (x -> -x, y -> -y, each turning the garment over: its layers swap heights; and a half
    turn) that lays every particle within ``tolerance_m`` of another: ``perm[i]`` is the
    particle nearest in 3-D to particle ``i``'s image. A shirt lying face down is the face-up
    one turned over, so its particle ``i`` lies where the face-up shirt's ``perm[i]`` lies.

    Args:
        flat_positions: (N, 3) particle positions of the canonical flat pose, metres.
        tolerance_m: Matching distance, metres.

    Returns:
        (N,) int index arrays, one per symmetry.

    """
    flat = np.asarray(flat_positions, np.float64)
    centre = flat.mean(0)
    centre[2] = 0.5 * (flat[:, 2].min() + flat[:, 2].max())
    found = [np.arange(len(flat))]
    for sx, sy in ((-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)):
        image = centre + (flat - centre) * np.array([sx, sy, sx * sy])
        perm, gap = _nearest(image, flat)
        if gap.max() <= tolerance_m and not any(np.array_equal(perm, f) for f in found):
            found.append(perm)
    return tuple(found)


def _nearest(points: np.ndarray, of: np.ndarray, chunk: int = 512) -> tuple[np.ndarray, np.ndarray]:
    """Index of the nearest row of ``of`` to each row of ``points``, and its distance."""
    index, gap = np.empty(len(points), np.int64), np.empty(len(points))
    for start in range(0, len(points), chunk):
        d = np.linalg.norm(points[start:start + chunk, None] - of[None], axis=2)
        index[start:start + chunk] = d.argmin(1)
        gap[start:start + chunk] = d.min(1)
    return index, gap


_MIRROR_X = np.diag([-1.0, 1.0])


@dataclass(frozen=True)
class Alignment:
    """The best table-plane motion of a state onto a target over the garment's symmetries."""

    distance_m: float
    """Mean particle distance after the motion, metres."""
    symmetry: int
    """Index of the relabelling used (0: the identity; :func:`particle_symmetries`)."""
    mirrored: bool
    """The state was mirrored (x -> -x) before the rotation: it is the target's mirror image."""
    rotation: np.ndarray
    """(2, 2) rotation applied to the state's x, y (after the mirror, if any)."""
    shift_m: np.ndarray
    """(2,) translation applied after it, metres."""

    def apply(self, positions: np.ndarray) -> np.ndarray:
        """``positions`` (N, 3) moved by the motion (heights kept), metres."""
        p = np.asarray(positions, np.float64)
        xy = p[:, :2] @ _MIRROR_X if self.mirrored else p[:, :2]
        return np.column_stack([xy @ self.rotation.T + self.shift_m, p[:, 2]])


def symmetric_alignment(positions: np.ndarray, target_positions: np.ndarray,
                        symmetries: tuple[np.ndarray, ...] = (), *,
                        mirror: bool = True) -> Alignment:
    """The smallest mean particle distance of ``positions`` moved onto the target, with the motion.

    Tried: the target relabelled by each of ``symmetries`` (particle ``i`` against target
    particle ``perm[i]``: a garment that lay face down, folded by where its sides lie), each
    with the state as it is and, with ``mirror``, mirrored (the target's mirror image: a
    garment folded by its own sides while face down); each moved by the least-squares rigid
    motion in the table plane, or not at all, whichever is closer. No symmetries: the identity.
    """
    a, b = _check_pair(positions, target_positions)
    best: Alignment | None = None
    for k, perm in enumerate(symmetries or (np.arange(len(a)),)):
        target = b[perm]
        for mirrored in (False, True) if mirror else (False,):
            xy = a[:, :2] @ _MIRROR_X if mirrored else a[:, :2]
            rotation, shift = rigid_align_2d(xy, target[:, :2])
            moved = np.column_stack([xy @ rotation.T + shift, a[:, 2]])
            candidates = [(float(np.linalg.norm(moved - target, axis=1).mean()), rotation, shift)]
            if not mirrored:
                candidates.append((particle_distance(a, target), np.eye(2), np.zeros(2)))
            distance, r, t = min(candidates, key=lambda c: c[0])
            if best is None or distance < best.distance_m:
                best = Alignment(distance_m=distance, symmetry=k, mirrored=mirrored, rotation=r,
                                 shift_m=t)
    assert best is not None
    return best


@dataclass(frozen=True)
class DeformableDistance:
    """Cloth Funnels' factorised distance to a goal, both parts divided by ``sqrt(area)``."""

    deformable: float
    """Mean residual after rigidly aligning the current state to the goal (dimensionless)."""
    rigid: float
    """Mean displacement of the goal under the rigid transform that aligns it to the current
    state (dimensionless)."""
    flipped: bool
    """True when the x-mirrored goal (the garment turned over) was closer."""


def _trimmed_align(
    src: np.ndarray, dst: np.ndarray, threshold: float, iterations: int
) -> np.ndarray:
    rotation, shift = rigid_align_2d(src, dst)
    aligned = src @ rotation.T + shift
    for _ in range(iterations):  # refit on the pairs that already agree (robust to sleeves)
        inliers = np.linalg.norm(aligned - dst, axis=1) < threshold
        rotation, shift = rigid_align_2d(src, dst, weights=inliers.astype(np.float64))
        aligned = src @ rotation.T + shift
    return aligned


def deformable_distance(
    positions: np.ndarray,
    goal_positions: np.ndarray,
    flat_area_m2: float,
    *,
    inlier_fraction: float = 0.3,
    iterations: int = 5,
) -> DeformableDistance:
    """Cloth Funnels' deformable distance of a state to a goal.

    Heights are dropped (both states projected on the table). For the goal and for the goal
    mirrored in x about its centroid, the current particles are rigidly aligned (2-D Kabsch,
    refit ``iterations`` times on pairs closer than ``inlier_fraction * sqrt(area)``) and the
    mean residual is the deformable part; the rigid part is how far the goal moves when aligned
    to the current state. The goal with the smaller deformable part is kept; both parts are
    divided by ``sqrt(flat_area_m2)``, making them scale invariant.

    Args:
        positions: (N, 3) current particle positions, metres.
        goal_positions: (N, 3) goal particle positions, metres.
        flat_area_m2: The garment's flat area, square metres.
        inlier_fraction: Inlier threshold as a fraction of ``sqrt(flat_area_m2)``.
        iterations: Trimmed refits of the alignment.

    """
    a, b = _check_pair(positions, goal_positions)
    if flat_area_m2 <= 0:
        raise ValueError(f"flat_area_m2 must be positive, got {flat_area_m2}")
    scale = float(np.sqrt(flat_area_m2))
    threshold = inlier_fraction * scale
    current = a[:, :2]
    goal = b[:, :2]
    mirrored = goal.copy()
    mirrored[:, 0] = 2.0 * goal[:, 0].mean() - goal[:, 0]
    results = []
    for flipped, target in ((False, goal), (True, mirrored)):
        aligned = _trimmed_align(current, target, threshold, iterations)
        deform = float(np.linalg.norm(aligned - target, axis=1).mean())
        moved = _trimmed_align(target, current, threshold, iterations)
        rigid = float(np.linalg.norm(moved - target, axis=1).mean())
        results.append((deform, rigid, flipped))
    deform, rigid, flipped = min(results, key=lambda r: r[0])
    return DeformableDistance(deformable=deform / scale, rigid=rigid / scale, flipped=flipped)
