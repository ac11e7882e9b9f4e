"""Camera pictures -> observation images, cloth colours and mesh normals (no SAPIEN import)."""

from __future__ import annotations

import colorsys

import numba as nb
import numpy as np

from garmentfw.types import CameraModel

__all__ = [
    "OPENCV_FROM_SAPIEN",
    "depth_from_position",
    "sample_cloth_rgb",
    "sapien_camera_pose",
    "vertex_normals",
]

OPENCV_FROM_SAPIEN = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
"""Rotation taking SAPIEN camera axes (x forward, y left, z up) to OpenCV's (x right, y down,
z forward): column i is SAPIEN axis i written in the OpenCV frame."""


def sapien_camera_pose(camera: CameraModel) -> np.ndarray:
    """4x4 world pose of a SAPIEN camera entity that sees what ``camera`` (OpenCV frame) sees."""
    pose = np.array(camera.world_from_camera, dtype=np.float64)
    out = pose.copy()
    out[:3, :3] = pose[:3, :3] @ OPENCV_FROM_SAPIEN
    return out


def depth_from_position(position: np.ndarray) -> np.ndarray:
    """(H, W) float32 depth along the optical axis from SAPIEN's ``Position`` picture.

    The picture holds OpenGL camera-frame points (-z forward); pixels that saw nothing have
    w = 0 and get depth 0 (the far plane is never reached on the table).
    """
    depth = -position[..., 2]
    return np.ascontiguousarray(depth, dtype=np.float32)


def sample_cloth_rgb(rng: np.random.Generator, hue: tuple[float, float],
                     saturation: tuple[float, float], value: tuple[float, float]) -> np.ndarray:
    """A cloth colour (3,) float in [0, 1] drawn uniformly from HSV ranges."""
    h, s, v = (float(rng.uniform(lo, hi)) for lo, hi in (hue, saturation, value))
    return np.array(colorsys.hsv_to_rgb(h % 1.0, s, v))


def vertex_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(N, 3) float32 unit vertex normals, area-weighted over incident triangles.

    A vertex without area around it gets +z.
    """
    v = np.ascontiguousarray(vertices, dtype=np.float64)
    t = np.ascontiguousarray(triangles, dtype=np.int64)
    return _vertex_normals(v, t)


@nb.njit(cache=True)
def _vertex_normals(v, t):  # pragma: no cover - compiled
    normals = np.zeros(v.shape, dtype=np.float64)
    for f in range(t.shape[0]):
        a, b, c = t[f, 0], t[f, 1], t[f, 2]
        u0, u1, u2 = v[b, 0] - v[a, 0], v[b, 1] - v[a, 1], v[b, 2] - v[a, 2]
        w0, w1, w2 = v[c, 0] - v[a, 0], v[c, 1] - v[a, 1], v[c, 2] - v[a, 2]
        n0 = u1 * w2 - u2 * w1  # twice the area times the unit normal
        n1 = u2 * w0 - u0 * w2
        n2 = u0 * w1 - u1 * w0
        for i in (a, b, c):
            normals[i, 0] += n0
            normals[i, 1] += n1
            normals[i, 2] += n2
    out = np.empty(v.shape, dtype=np.float32)
    for i in range(v.shape[0]):
        length = np.sqrt(normals[i, 0] ** 2 + normals[i, 1] ** 2 + normals[i, 2] ** 2)
        if length < 1e-12:
            out[i, 0], out[i, 1], out[i, 2] = 0.0, 0.0, 1.0
        else:
            for k in range(3):
                out[i, k] = normals[i, k] / length
    return out
