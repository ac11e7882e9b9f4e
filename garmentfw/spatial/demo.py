"""A real garment template placed rigidly on the table and seen from the top-down camera.

For pictures (``garmentfw spatial show``) and tests: it needs no simulator. The garment comes
from :mod:`garmentfw.garments` (template mesh, keypoints, canonical target); it is rotated about
the table centre and shifted, then rasterised. Standing in for a simulator, the demo says where
its arms are (:attr:`Observation.arms`): by default two arms facing each other across the table
as in the APS-Net rig.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from garmentfw.camera import top_down_camera, world_to_pixel
from garmentfw.types import ArmBase, CameraModel, GarmentCategory, Observation, PrivilegedState

__all__ = ["garment_observation"]

_TABLE_RGB = (120, 120, 120)
_CLOTH_RGB = (60, 110, 200)


def garment_observation(
    category: GarmentCategory | str = GarmentCategory.LONG_SLEEVE,
    *,
    rotation_rad: float = 0.0,
    shift_m: tuple[float, float] = (0.0, 0.0),
    camera: CameraModel | None = None,
    arms: Sequence[ArmBase] | None = None,
) -> Observation:
    """An observation of a flat garment under a rigid motion, with state and canonical target.

    Args:
        category: Garment category (its default template shape).
        rotation_rad: Rotation about the table centre (z axis), radians.
        shift_m: Translation (x, y) after the rotation, metres.
        camera: Observation camera; default :func:`garmentfw.camera.top_down_camera`.
        arms: The arms the observation reports; default ``ArmBase.facing_pair(0.765,
            reach_m=0.85)`` (APS-Net's bases at x = +-0.765 m and UR5 reach).

    """
    from garmentfw.garments import build_mesh, default_spec, target
    from garmentfw.garments.raster import rasterize_triangles

    camera = camera or top_down_camera()
    mesh = build_mesh(default_spec(GarmentCategory(category)))
    goal = target(mesh, camera)
    c, s = math.cos(rotation_rad), math.sin(rotation_rad)
    rest = mesh.rest_positions.astype(np.float64)
    positions = rest.copy()
    positions[:, 0] = c * rest[:, 0] - s * rest[:, 1] + shift_m[0]
    positions[:, 1] = s * rest[:, 0] + c * rest[:, 1] + shift_m[1]
    positions = positions.astype(np.float32)
    pixels = world_to_pixel(camera, positions)
    mask = rasterize_triangles(pixels, mesh.triangles, (camera.height, camera.width))
    rgb = np.empty((*mask.shape, 3), np.uint8)
    rgb[:] = _TABLE_RGB
    rgb[mask] = _CLOTH_RGB
    height_m = float(camera.world_from_camera[2, 3])
    depth = np.full(mask.shape, height_m, np.float32)
    depth[mask] -= np.float32(max(float(positions[:, 2].max()), 0.0))
    keypoints = dict(mesh.keypoint_positions(positions))
    return Observation(
        rgb=rgb,
        depth=depth,
        mask=mask,
        camera=camera,
        state=PrivilegedState(particle_positions=positions, keypoints=keypoints),
        target=goal,
        arms=tuple(arms) if arms is not None else ArmBase.facing_pair(0.765, reach_m=0.85),
    )
