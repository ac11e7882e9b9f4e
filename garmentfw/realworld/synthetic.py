"""A synthetic table scene seen by any pinhole camera: for checking the warp and ``garmentfw act``.

The table plane z = 0 carries a smooth colour pattern; flat garment patches (discs on the
table) and raised ones (axis-aligned boxes standing on it) are drawn in a garment colour.
Each pixel's centre ray is intersected exactly with the plane and the boxes (the nearest hit
wins), as a renderer with one sample per pixel would. A camera looking down from a tilt and the
top-down camera see the same scene, so a warp between them can be checked to the pixel.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from garmentfw.types import CameraModel

__all__ = ["Box", "Disc", "TableScene", "look_at_camera", "render_scene", "table_pattern"]

_GARMENT_TINT = np.array([40.0, 70.0, 200.0])


@dataclass(frozen=True)
class Disc:
    """A flat garment patch on the table: a disc."""

    centre_m: tuple[float, float]
    """(x, y) of its centre, metres."""
    radius_m: float
    """Radius, metres."""


@dataclass(frozen=True)
class Box:
    """A raised garment part: an axis-aligned box standing on the table."""

    low_m: tuple[float, float]
    """(x, y) of its corner with the smallest coordinates, metres."""
    high_m: tuple[float, float]
    """(x, y) of the opposite corner, metres."""
    height_m: float
    """Height of its top above the table, metres."""


@dataclass(frozen=True)
class TableScene:
    """The garment patches on the table."""

    discs: Sequence[Disc] = ()
    """Flat patches."""
    boxes: Sequence[Box] = ()
    """Raised parts."""


def look_at_camera(eye_m: Sequence[float], target_m: Sequence[float], *, width: int = 640,
                   height: int = 480, fovy_rad: float = np.radians(45.0)) -> CameraModel:
    """A pinhole camera at ``eye_m`` looking at ``target_m`` (metres), image rows pointing down.

    Square pixels, the principal point at the image centre; the view may not be vertical.
    """
    fy = 0.5 * height / np.tan(0.5 * fovy_rad)
    intrinsics = np.array([[fy, 0.0, (width - 1) / 2.0], [0.0, fy, (height - 1) / 2.0],
                           [0.0, 0.0, 1.0]])
    forward = np.asarray(target_m, np.float64) - np.asarray(eye_m, np.float64)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    pose = np.eye(4)
    pose[:3, :3] = np.stack([right, np.cross(forward, right), forward], axis=1)
    pose[:3, 3] = eye_m
    return CameraModel(width=width, height=height, intrinsics=intrinsics, world_from_camera=pose)


def table_pattern(x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
    """(..., 3) float colour of the table (and, tinted, of the garment) at world (x, y)."""
    red = 128 + 90 * np.sin(2 * np.pi * x_m / 0.3)
    green = 128 + 90 * np.sin(2 * np.pi * y_m / 0.25)
    blue = 128 + 60 * np.cos(2 * np.pi * (x_m + y_m) / 0.4)
    return np.stack([red, green, blue], axis=-1)


def render_scene(camera: CameraModel, scene: TableScene) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rgb uint8, depth float32 metres along the optical axis, garment mask bool) of ``camera``."""
    rows, cols = np.meshgrid(np.arange(camera.height), np.arange(camera.width), indexing="ij")
    rays = np.stack([cols, rows, np.ones_like(rows)], -1) @ np.linalg.inv(camera.intrinsics).T
    rotation, origin = camera.world_from_camera[:3, :3], camera.world_from_camera[:3, 3]
    directions = rays @ rotation.T  # world direction per unit of optical-axis depth
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -origin[2] / directions[..., 2]
    t = np.where(t > 0, t, np.inf)
    garment = np.zeros(t.shape, bool)
    for box in scene.boxes:
        hit = _box_entry(origin, directions, box)
        garment |= hit < t
        t = np.minimum(t, hit)
    points = origin + directions * np.where(np.isfinite(t), t, 0.0)[..., None]
    for disc in scene.discs:
        on_table = np.abs(points[..., 2]) < 1e-9
        garment |= on_table & (np.hypot(points[..., 0] - disc.centre_m[0],
                                        points[..., 1] - disc.centre_m[1]) <= disc.radius_m)
    colour = table_pattern(points[..., 0], points[..., 1])
    colour = np.where(garment[..., None], 0.4 * colour + _GARMENT_TINT, colour)
    depth = np.where(np.isfinite(t), t, 0.0)  # rays scaled to unit optical depth: t is depth
    return (np.clip(np.rint(colour), 0, 255).astype(np.uint8), depth.astype(np.float32), garment)


def _box_entry(origin: np.ndarray, directions: np.ndarray, box: Box) -> np.ndarray:
    """Ray parameter where each ray enters the box (inf where it misses), slab method."""
    low = np.array([box.low_m[0], box.low_m[1], 0.0])
    high = np.array([box.high_m[0], box.high_m[1], box.height_m])
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (low - origin) / directions
        b = (high - origin) / directions
    near = np.nanmax(np.minimum(a, b), axis=-1)
    far = np.nanmin(np.maximum(a, b), axis=-1)
    return np.where((far >= near) & (near > 0), near, np.inf)
