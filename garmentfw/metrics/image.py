"""Image metrics: garment area and coverage from a mask, IoU with the canonical target mask."""

from __future__ import annotations

import numpy as np

from garmentfw.camera import pixel_to_world
from garmentfw.types import CameraModel

__all__ = ["coverage", "iou", "mask_area_m2", "pixel_area_map_m2"]


def pixel_area_map_m2(camera: CameraModel, *, plane_z_m: float = 0.0) -> np.ndarray:
    """(H, W) area each pixel covers on the plane ``z = plane_z_m``, square metres.

    The four corners of every pixel are back-projected onto the plane and the quadrilateral's
    area is taken (shoelace formula), so any pinhole camera pose is handled exactly.
    """
    rows, cols = np.meshgrid(
        np.arange(camera.height + 1) - 0.5, np.arange(camera.width + 1) - 0.5, indexing="ij"
    )
    corners = pixel_to_world(camera, np.stack([rows, cols], -1), plane_z_m=plane_z_m)[..., :2]
    a, b = corners[:-1, :-1], corners[:-1, 1:]
    c, d = corners[1:, 1:], corners[1:, :-1]
    x = np.stack([a[..., 0], b[..., 0], c[..., 0], d[..., 0]], -1)
    y = np.stack([a[..., 1], b[..., 1], c[..., 1], d[..., 1]], -1)
    twice = (x * np.roll(y, -1, -1) - np.roll(x, -1, -1) * y).sum(-1)
    return 0.5 * np.abs(twice)


def mask_area_m2(mask: np.ndarray, camera: CameraModel, *, plane_z_m: float = 0.0) -> float:
    """Area of the table plane that a (H, W) bool mask covers, square metres."""
    mask = np.asarray(mask, bool)
    if mask.shape != (camera.height, camera.width):
        raise ValueError(
            f"mask {mask.shape} does not match the camera {(camera.height, camera.width)}"
        )
    return float(pixel_area_map_m2(camera, plane_z_m=plane_z_m)[mask].sum())


def coverage(mask: np.ndarray, camera: CameraModel, flat_area_m2: float) -> float:
    """Garment coverage: mask area on the table plane / the garment's flat area (``C / C_max``).

    Args:
        mask: (H, W) bool garment mask.
        camera: The camera that took the mask.
        flat_area_m2: Area the garment covers when laid flat, square metres.

    Returns:
        Dimensionless coverage; 1 for the flat garment up to rasterisation (pixel) error, 0 for
        an empty mask. Not clipped: a stretched or mis-segmented garment can exceed 1.

    """
    if flat_area_m2 <= 0:
        raise ValueError(f"flat_area_m2 must be positive, got {flat_area_m2}")
    return mask_area_m2(mask, camera) / float(flat_area_m2)


def iou(mask: np.ndarray, target_mask: np.ndarray) -> float:
    """Intersection over union of two (H, W) bool masks, in [0, 1].

    Deliberately neither rotation- nor translation-invariant (as in APS-Net and Cloth Funnels):
    the garment must lie where and how the canonical target lies. Two empty masks give 0.
    """
    a, b = np.asarray(mask, bool), np.asarray(target_mask, bool)
    if a.shape != b.shape:
        raise ValueError(f"mask {a.shape} and target mask {b.shape} differ in shape")
    union = int(np.logical_or(a, b).sum())
    return float(np.logical_and(a, b).sum()) / union if union else 0.0
