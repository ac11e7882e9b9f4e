"""Pixels <-> world points for a pinhole camera (the one documented mapping).

Pixels are (row, col) with the centre of pixel (0, 0) at (0, 0); the camera frame is OpenCV's
(x right, y down, z forward); world points are metres.
"""

from __future__ import annotations

import math

import numpy as np

from garmentfw.types import CameraModel

__all__ = ["pixel_to_world", "pixel_to_world_at_depth", "top_down_camera", "world_to_pixel"]


def top_down_camera(
    *, width: int = 128, height: int = 128, height_m: float = 2.0, fovy_rad: float = math.radians(39.6)
) -> CameraModel:
    """A camera at (0, 0, height_m) looking straight down at the table.

    Image rows grow towards -y (the far side of the table as seen from the front), columns
    towards +x (the right arm). Defaults follow Cloth Funnels: 2 m up, 39.6 deg vertical field of view.

    Args:
        width: Image width, pixels.
        height: Image height, pixels.
        height_m: Camera height above the table top, metres.
        fovy_rad: Vertical field of view, radians.

    """
    fy = 0.5 * height / math.tan(0.5 * fovy_rad)
    intrinsics = np.array(
        [[fy, 0.0, (width - 1) / 2.0], [0.0, fy, (height - 1) / 2.0], [0.0, 0.0, 1.0]]
    )
    pose = np.eye(4)
    # camera x -> world +x, camera y (down the image) -> world -y, camera z (forward) -> world -z
    pose[:3, :3] = np.diag([1.0, -1.0, -1.0])
    pose[:3, 3] = (0.0, 0.0, height_m)
    return CameraModel(width=width, height=height, intrinsics=intrinsics, world_from_camera=pose)


def world_to_pixel(camera: CameraModel, points_world: np.ndarray) -> np.ndarray:
    """Project (..., 3) world points (metres) to (..., 2) float pixels (row, col)."""
    points = np.asarray(points_world, dtype=np.float64)
    camera_from_world = np.linalg.inv(camera.world_from_camera)
    p = points @ camera_from_world[:3, :3].T + camera_from_world[:3, 3]
    uvw = p @ camera.intrinsics.T
    col = uvw[..., 0] / uvw[..., 2]
    row = uvw[..., 1] / uvw[..., 2]
    return np.stack([row, col], axis=-1)


def pixel_to_world(
    camera: CameraModel,
    pixels: np.ndarray,
    *,
    depth_m: np.ndarray | float | None = None,
    plane_z_m: float = 0.0,
) -> np.ndarray:
    """Back-project (..., 2) pixels (row, col) to (..., 3) world points, metres.

    Args:
        camera: The camera.
        pixels: Float pixel coordinates (row, col).
        depth_m: Depth along the optical axis for each pixel; when None the ray is intersected
            with the horizontal plane ``z = plane_z_m`` instead.
        plane_z_m: Height of the intersection plane, metres (table top by default).

    """
    px = np.asarray(pixels, dtype=np.float64)
    k_inv = np.linalg.inv(camera.intrinsics)
    homogeneous = np.stack([px[..., 1], px[..., 0], np.ones(px.shape[:-1])], axis=-1)
    rays = homogeneous @ k_inv.T  # camera-frame points at depth 1
    rotation, origin = camera.world_from_camera[:3, :3], camera.world_from_camera[:3, 3]
    if depth_m is not None:
        camera_points = rays * np.asarray(depth_m, dtype=np.float64)[..., None]
        return camera_points @ rotation.T + origin
    directions = rays @ rotation.T
    t = (plane_z_m - origin[2]) / directions[..., 2]
    return origin + directions * t[..., None]


def pixel_to_world_at_depth(camera: CameraModel, pixel: np.ndarray, depth_image: np.ndarray
                            ) -> np.ndarray:
    """Back-project one (row, col) pixel to a (3,) world point, metres.

    The depth (metres along the optical axis) is the depth image's value under the nearest
    pixel, clipped to the image.
    """
    depth = np.asarray(depth_image)
    row = int(np.clip(round(float(pixel[0])), 0, depth.shape[0] - 1))
    col = int(np.clip(round(float(pixel[1])), 0, depth.shape[1] - 1))
    return pixel_to_world(camera, np.asarray(pixel, np.float64), depth_m=float(depth[row, col]))
