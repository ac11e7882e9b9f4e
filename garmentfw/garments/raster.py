"""Triangle rasterisation on the pixel grid (NumPy only)."""

from __future__ import annotations

import numpy as np

__all__ = ["rasterize_triangles"]

_BOX_PX = 8
"""Triangles whose pixel bounding box fits in this many rows and columns are drawn together."""


def rasterize_triangles(pixels: np.ndarray, triangles: np.ndarray,
                        shape: tuple[int, int]) -> np.ndarray:
    """Mask of the pixel centres covered by any triangle.

    Args:
        pixels: (N, 2) float vertex pixels (row, col); the centre of pixel (0, 0) is (0, 0).
        triangles: (M, 3) vertex indices.
        shape: (height, width) of the mask.

    Returns:
        (height, width) bool mask.

    """
    h, w = shape
    mask = np.zeros((h, w), dtype=bool)
    tri = pixels[np.asarray(triangles)]  # (M, 3, 2)
    lo = np.clip(np.ceil(tri.min(axis=1) - 1e-9), 0, [h - 1, w - 1]).astype(int)
    hi = np.clip(np.floor(tri.max(axis=1) + 1e-9), -1, [h - 1, w - 1]).astype(int)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    drawn = (hi >= lo).all(axis=1) & (np.abs(area) > 1e-12)
    small = drawn & ((hi - lo + 1) <= _BOX_PX).all(axis=1)
    _small_triangles(mask, tri[small], lo[small], hi[small], np.sign(area[small]))
    for k in np.flatnonzero(drawn & ~small):
        rr, cc = np.mgrid[lo[k, 0]: hi[k, 0] + 1, lo[k, 1]: hi[k, 1] + 1]
        p = np.stack([rr, cc], axis=-1).astype(np.float64)
        s = np.sign(area[k])
        inside = np.ones(rr.shape, dtype=bool)
        for u, v in ((a[k], b[k]), (b[k], c[k]), (c[k], a[k])):
            cross = (v[0] - u[0]) * (p[..., 1] - u[1]) - (v[1] - u[1]) * (p[..., 0] - u[0])
            inside &= s * cross >= -1e-9
        mask[rr[inside], cc[inside]] = True
    return mask


def _small_triangles(mask: np.ndarray, tri: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                     sign: np.ndarray) -> None:
    """Draw triangles with small bounding boxes in one pass (the same test as one at a time).

    Each triangle's box is padded to the largest box; the padding is outside the box and so
    never drawn. The edge functions are the same float64 expressions as the loop's.
    """
    if len(tri) == 0:
        return
    rows, cols = (hi - lo + 1).max(axis=0)
    rr = lo[:, 0, None, None] + np.arange(rows)[None, :, None]  # (T, rows, 1)
    cc = lo[:, 1, None, None] + np.arange(cols)[None, None, :]  # (T, 1, cols)
    inside = (rr <= hi[:, 0, None, None]) & (cc <= hi[:, 1, None, None])
    p0, p1 = rr.astype(np.float64), cc.astype(np.float64)
    s = sign[:, None, None]
    for m, n in ((0, 1), (1, 2), (2, 0)):
        u, v = tri[:, m, :, None, None], tri[:, n, :, None, None]
        cross = (v[:, 0] - u[:, 0]) * (p1 - u[:, 1]) - (v[:, 1] - u[:, 1]) * (p0 - u[:, 0])
        inside &= s * cross >= -1e-9
    rr, cc = np.broadcast_arrays(rr, cc)
    mask[rr[inside], cc[inside]] = True
