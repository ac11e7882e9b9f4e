"""Garment meshes: the frozen record and the block-structured, two-layer mesher.

A template describes a garment's flat outline as a few quadrilateral *blocks*, each a Coons patch
over four boundary polylines, meshed with a structured grid of near-uniform spacing. Blocks share
nodes along common sides. The 2D sheet is then doubled into a back layer and a front layer that
share the nodes on the seams, so that openings (neck, waist, cuffs, hem, leg openings) stay open.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from garmentfw.types import GarmentCategory, GarmentSpec

__all__ = ["BACK", "FRONT", "SEAM", "GarmentMesh", "SheetBuilder"]

BACK = 0
"""Layer id of back-layer particles (lying on the table in the canonical pose)."""
FRONT = 1
"""Layer id of front-layer particles (on top in the canonical pose)."""
SEAM = 2
"""Layer id of seam particles shared by both layers."""


@dataclass(frozen=True, eq=False)
class GarmentMesh:
    """A garment particle mesh in its canonical flat pose (centred at the origin, on the table)."""

    category: GarmentCategory | str
    """Garment category (see :attr:`garmentfw.types.GarmentSpec.category`)."""
    spec: GarmentSpec
    """The spec the mesh was built from."""
    rest_positions: np.ndarray
    """(N, 3) float32 particle positions of the canonical flat pose, metres."""
    triangles: np.ndarray
    """(M, 3) int32 particle indices; back-layer triangles wind clockwise seen from above."""
    layer: np.ndarray
    """(N,) int8 layer id per particle: BACK (0), FRONT (1) or SEAM (2, shared by both)."""
    uv: np.ndarray
    """(N, 2) float32 flat-pattern (x, y) of each particle, metres (both layers share it)."""
    keypoints: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Keypoint name -> int32 indices of the particle group that defines it."""
    flat_area_m2: float = 0.0
    """Area of the flat outline (both layers overlap), square metres."""
    layer_gap_m: float = 0.015
    """Vertical distance between the two layers in the flat pose, metres."""

    @property
    def particle_count(self) -> int:
        """Number of particles N."""
        return int(self.rest_positions.shape[0])

    def keypoint_positions(self, positions: np.ndarray) -> dict[str, np.ndarray]:
        """Keypoint name -> (3,) mean position of its particle group for given (N, 3) positions."""
        pos = np.asarray(positions, dtype=np.float64)
        return {name: pos[idx].mean(axis=0) for name, idx in self.keypoints.items()}


def _coons(bottom: np.ndarray, top: np.ndarray, left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Transfinite (Coons) interpolation: grid (nx+1, ny+1, 2) from four boundary polylines.

    ``bottom``/``top`` run left to right (nx+1 points); ``left``/``right`` bottom to top (ny+1).
    """
    nx, ny = len(bottom) - 1, len(left) - 1
    s = np.linspace(0.0, 1.0, nx + 1)[:, None, None]
    t = np.linspace(0.0, 1.0, ny + 1)[None, :, None]
    b, tp = bottom[:, None, :], top[:, None, :]
    lf, rt = left[None, :, :], right[None, :, :]
    p00, p10, p01, p11 = bottom[0], bottom[-1], top[0], top[-1]
    return (
        (1 - t) * b + t * tp + (1 - s) * lf + s * rt
        - ((1 - s) * (1 - t) * p00 + s * (1 - t) * p10 + (1 - s) * t * p01 + s * t * p11)
    )


def polyline(points: np.ndarray, count: int) -> np.ndarray:
    """``count + 1`` points spaced evenly by arc length along a polyline of (K, 2) vertices."""
    pts = np.asarray(points, dtype=np.float64)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    samples = np.linspace(0.0, arc[-1], count + 1)
    return np.stack([np.interp(samples, arc, pts[:, k]) for k in range(2)], axis=1)


def divisions(length_m: float, resolution_m: float) -> int:
    """Number of grid segments for a side of the given length (at least 2)."""
    return max(2, round(length_m / resolution_m))


class SheetBuilder:
    """Collects blocks into one 2D triangle sheet with shared nodes along common sides."""

    def __init__(self) -> None:
        self._points: list[np.ndarray] = []
        self._count = 0
        self._triangles: list[np.ndarray] = []

    def block(
        self,
        bottom: np.ndarray,
        top: np.ndarray,
        left: np.ndarray,
        right: np.ndarray,
        *,
        shared: Mapping[str, np.ndarray] | None = None,
    ) -> np.ndarray:
        """Mesh one block and return its (nx+1, ny+1) node ids.

        Args:
            bottom: (nx+1, 2) bottom side, left to right, metres.
            top: (nx+1, 2) top side, left to right, metres.
            left: (ny+1, 2) left side, bottom to top, metres.
            right: (ny+1, 2) right side, bottom to top, metres.
            shared: Side name (``bottom``/``top``/``left``/``right``) -> node ids of an existing
                block that this side reuses (same count and order as the side's points).

        """
        grid = _coons(bottom, top, left, right)
        nx, ny = grid.shape[0] - 1, grid.shape[1] - 1
        ids = -np.ones((nx + 1, ny + 1), dtype=np.int64)
        views = {"bottom": ids[:, 0], "top": ids[:, -1], "left": ids[0, :], "right": ids[-1, :]}
        for side, existing in (shared or {}).items():
            views[side][:] = np.asarray(existing)
        new = ids < 0
        ids[new] = np.arange(self._count, self._count + int(new.sum()))
        self._count += int(new.sum())
        self._points.append(grid[new])
        i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
        a, b, c, d = ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]
        flip = ((i + j) % 2).astype(bool)  # alternate diagonals: no preferred shear direction
        t1 = np.where(flip[..., None], np.stack([a, b, d], -1), np.stack([a, b, c], -1))
        t2 = np.where(flip[..., None], np.stack([b, c, d], -1), np.stack([a, c, d], -1))
        self._triangles.append(np.concatenate([t1.reshape(-1, 3), t2.reshape(-1, 3)]))
        return ids

    def sheet(self) -> tuple[np.ndarray, np.ndarray]:
        """(points (n, 2) float64, triangles (m, 3) int64, counter-clockwise)."""
        pts = np.concatenate(self._points)
        tri = np.concatenate(self._triangles)
        e1, e2 = pts[tri[:, 1]] - pts[tri[:, 0]], pts[tri[:, 2]] - pts[tri[:, 0]]
        cw = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] < 0
        tri[cw] = tri[cw][:, ::-1]
        return pts, tri


def boundary_nodes(triangles: np.ndarray) -> np.ndarray:
    """Ids of the nodes on boundary edges (edges used by exactly one triangle)."""
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]],
                                    triangles[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(edges, axis=0, return_counts=True)
    return np.unique(uniq[counts == 1])


def sheet_area(points: np.ndarray, triangles: np.ndarray) -> float:
    """Total area of a 2D triangle sheet, square metres."""
    e1 = points[triangles[:, 1]] - points[triangles[:, 0]]
    e2 = points[triangles[:, 2]] - points[triangles[:, 0]]
    return float(0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum())


def layered(
    points: np.ndarray,
    triangles: np.ndarray,
    open_nodes: np.ndarray | None,
    *,
    layer_gap_m: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Double a sheet into back and front layers joined at the seams.

    Args:
        points: (n, 2) flat sheet nodes, metres.
        triangles: (m, 3) counter-clockwise triangles of the sheet.
        open_nodes: Boundary node ids on openings (not joined); None for a single-layer sheet.
        layer_gap_m: Vertical gap between the layers, metres.

    Returns:
        (positions (N, 3), triangles (M, 3), layer (N,), uv (N, 2)), with the back layer at
        ``z = layer_gap_m / 2`` so that particles of radius ``gap / 2`` rest on the table.

    """
    n = len(points)
    z0 = 0.5 * layer_gap_m
    if open_nodes is None:
        pos = np.column_stack([points, np.full(n, z0)])
        return pos, triangles[:, ::-1].copy(), np.zeros(n, np.int8), points.copy()
    seam = np.zeros(n, bool)
    seam[boundary_nodes(triangles)] = True
    seam[np.asarray(open_nodes, dtype=np.int64)] = False
    front_ids = np.arange(n)
    free = ~seam
    front_ids[free] = n + np.arange(int(free.sum()))
    uv = np.concatenate([points, points[free]])
    z = np.concatenate([np.where(seam, z0 + 0.5 * layer_gap_m, z0),
                        np.full(int(free.sum()), z0 + layer_gap_m)])
    layer = np.concatenate([np.where(seam, SEAM, BACK), np.full(int(free.sum()), FRONT)])
    back_tris = triangles[:, ::-1]  # seen from above the back layer faces down
    front_tris = front_ids[triangles]
    pos = np.column_stack([uv, z])
    return pos, np.concatenate([back_tris, front_tris]), layer.astype(np.int8), uv
