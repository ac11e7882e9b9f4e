"""The pinch gripper: what a picker coming down at a table point closes on.

A picker lowered along the vertical line through a point meets the top-most cloth surface
under it; its fingers close on the particle nearest that contact and on the particles of the
same sheet around it, within the pad radius. Neighbours are followed along the mesh edges, so
a pinch on a fold takes the top layer only, and two layers only where they are one (a seam).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

__all__ = ["MeshGraph", "contact_particle", "pinch"]


@dataclass(frozen=True, eq=False)
class MeshGraph:
    """The edges of a triangle mesh as CSR adjacency (particle -> neighbouring particles)."""

    ptr: np.ndarray
    """(N+1,) int64 offsets into ``idx``."""
    idx: np.ndarray
    """Neighbour particle indices."""

    @classmethod
    def from_triangles(cls, triangles: np.ndarray, count: int) -> MeshGraph:
        """Adjacency of the ``count`` particles joined by the edges of ``triangles`` (M, 3)."""
        t = np.asarray(triangles, dtype=np.int64)
        e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
        e = np.unique(np.concatenate([e, e[:, ::-1]]), axis=0)  # sorted by (from, to)
        ptr = np.zeros(count + 1, np.int64)
        np.add.at(ptr, e[:, 0] + 1, 1)
        return cls(ptr=np.cumsum(ptr), idx=e[:, 1].copy())

    def neighbours(self, i: int) -> np.ndarray:
        """Particles sharing an edge with particle ``i``."""
        return self.idx[self.ptr[i]: self.ptr[i + 1]]


def contact_particle(positions: np.ndarray, triangles: np.ndarray, point_xy: np.ndarray, *,
                     search_radius_m: float) -> int | None:
    """The particle a picker lowered at ``point_xy`` (metres) touches first, or None (a miss).

    The top-most triangle crossed by the vertical line through the point is the surface the
    picker meets; its vertex nearest the crossing is the contact. Off the cloth's outline (no
    triangle crossed), the highest particle within ``search_radius_m`` of the line counts, so
    that a point on the edge of the garment's image still grasps the edge.
    """
    pos = np.asarray(positions, dtype=np.float64)
    q = np.asarray(point_xy, dtype=np.float64)[:2]
    tri = np.asarray(triangles, dtype=np.int64)
    a, b, c = pos[tri[:, 0]], pos[tri[:, 1]], pos[tri[:, 2]]
    # barycentric coordinates of q in each triangle's projection on the table
    v0, v1, vq = b[:, :2] - a[:, :2], c[:, :2] - a[:, :2], q - a[:, :2]
    den = v0[:, 0] * v1[:, 1] - v1[:, 0] * v0[:, 1]
    ok = np.abs(den) > 1e-12
    safe = np.where(ok, den, 1.0)
    u = (vq[:, 0] * v1[:, 1] - v1[:, 0] * vq[:, 1]) / safe
    v = (v0[:, 0] * vq[:, 1] - vq[:, 0] * v0[:, 1]) / safe
    inside = ok & (u >= 0) & (v >= 0) & (u + v <= 1)
    if inside.any():
        hits = np.flatnonzero(inside)
        z = (1 - u[hits] - v[hits]) * a[hits, 2] + u[hits] * b[hits, 2] + v[hits] * c[hits, 2]
        top = hits[int(np.argmax(z))]
        hit = np.array([q[0], q[1], float(z.max())])
        corners = tri[top]
        return int(corners[np.argmin(np.linalg.norm(pos[corners] - hit, axis=1))])
    near = np.flatnonzero(np.linalg.norm(pos[:, :2] - q, axis=1) <= search_radius_m)
    if len(near) == 0:
        return None
    return int(near[np.argmax(pos[near, 2])])


def pinch(positions: np.ndarray, graph: MeshGraph, contact: int, *, pad_radius_m: float,
          stack_depth_m: float = 0.0) -> np.ndarray:
    """The particles a pinch at ``contact`` holds, as sorted int32 indices.

    The contact and, walking the mesh edges from it, every particle within ``pad_radius_m``
    (metres, in space) of the contact; with ``stack_depth_m`` > 0 also every particle within
    ``pad_radius_m`` of it on the table and at most ``stack_depth_m`` below it, whatever sheet
    it belongs to (fingers that close through a stack of layers).
    """
    pos = np.asarray(positions, dtype=np.float64)
    centre = pos[contact]
    held = {contact}
    queue = deque([contact])
    while queue:
        i = queue.popleft()
        for j in graph.neighbours(i):
            j = int(j)
            if j not in held and np.linalg.norm(pos[j] - centre) <= pad_radius_m:
                held.add(j)
                queue.append(j)
    if stack_depth_m > 0.0:
        below = centre[2] - pos[:, 2]
        stack = (np.linalg.norm(pos[:, :2] - centre[:2], axis=1) <= pad_radius_m) & (below >= 0.0) \
            & (below <= stack_depth_m)
        held.update(int(i) for i in np.flatnonzero(stack))
    return np.array(sorted(held), dtype=np.int32)
