"""Camera pictures -> observation images, cloth colours and mesh normals (no SAPIEN import)."""

from __future__ import annotations

import colorsys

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
    """(N, 3) float32 unit vertex normals, area-weighted over incident triangles."""
    v = np.asarray(vertices, dtype=np.float32)
    t = np.asarray(triangles, dtype=np.int64)
    face = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    index = t.ravel()
    repeated = np.repeat(face, 3, axis=0)
    normals = np.stack(
        [np.bincount(index, weights=repeated[:, k], minlength=len(v)) for k in range(3)], axis=1
    ).astype(np.float64)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals /= np.maximum(length, 1e-12)
    normals[length[:, 0] < 1e-12] = (0.0, 0.0, 1.0)
    return normals.astype(np.float32)
