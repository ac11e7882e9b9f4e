"""APS-Net action decoding: a transformed-image pixel -> grasp/place pixels -> world points.

In transform ``k`` the action at pixel ``(row, col)`` with half-width ``w`` and place distance
``d`` (both in transformed pixels, from the :class:`TransformSet`) is

- fling: grasps ``(row, col - w)`` (left arm) and ``(row, col + w)`` (right arm), the paper's
  ``(x, y -+ w)`` with the grasp axis along our columns (the axis between the arm bases);
- pick-and-place: pick ``(row, col)``, place ``(row, col + d)``.

Mapped back, the fling's grasp axis and the place displacement point along the world angle
``theta_k`` (from +x towards +y); for ``|theta_k| <= 90 deg`` the ``-w`` grasp has the smaller
world x, so the left arm (base at -x) takes it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from garmentfw.camera import pixel_to_world
from garmentfw.spatial.transforms import TransformSet
from garmentfw.spatial.warp import lookup_nearest
from garmentfw.types import CameraModel, Observation, PrimitiveAction, PrimitiveKind

__all__ = [
    "ARM_BASES_XY_M",
    "action_offsets_px",
    "decode_action",
    "nearest_arm",
    "pixels_to_world",
]

ARM_BASES_XY_M: Mapping[str, tuple[float, float]] = {"left": (-0.765, 0.0), "right": (0.765, 0.0)}
"""Arm base positions on the table plane, metres (left at -x, right at +x)."""


def action_offsets_px(transforms: TransformSet, kind: PrimitiveKind) -> np.ndarray:
    """(P, 2) offsets (row, col) of an action's points from its pixel, in transformed pixels.

    Fling: ``[left grasp, right grasp]``; pick-and-place: ``[pick, place]``.
    """
    if kind is PrimitiveKind.FLING:
        w = transforms.fling_half_width_px
        return np.array([[0.0, -w], [0.0, w]])
    if kind is PrimitiveKind.PICK_PLACE:
        return np.array([[0.0, 0.0], [0.0, transforms.place_distance_px]])
    raise ValueError(f"spatial action maps decode fling and pick_place, not {kind}")


def pixels_to_world(
    camera: CameraModel,
    pixels: np.ndarray,
    *,
    depth: np.ndarray | None = None,
    mask: np.ndarray | None = None,
) -> np.ndarray:
    """(N, 2) observation pixels -> (N, 3) world points, metres.

    A pixel on the garment (``mask``) is back-projected with the depth image, so the point lies
    on the cloth's top surface; any other pixel meets the table plane ``z = 0``.
    """
    pixels = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
    points = pixel_to_world(camera, pixels)
    if depth is not None:
        on_cloth = (
            np.ones(len(pixels), bool) if mask is None else lookup_nearest(mask, pixels, fill=False)
        )
        d = lookup_nearest(depth, pixels, fill=0.0).astype(np.float64)
        use = on_cloth & (d > 0) & np.isfinite(d)
        if use.any():
            lifted = pixel_to_world(camera, pixels[use], depth_m=d[use])
            lifted[:, 2] = np.maximum(lifted[:, 2], 0.0)
            points[use] = lifted
    return points


def nearest_arm(point_world: np.ndarray, arms: Sequence[str] = ("left", "right")) -> str:
    """Return the arm whose base is nearest to a world point (ties go to the first)."""
    xy = np.asarray(point_world, dtype=np.float64)[:2]
    distances = [np.hypot(*(xy - np.asarray(ARM_BASES_XY_M[a]))) for a in arms]
    return arms[int(np.argmin(distances))]


def decode_action(
    transforms: TransformSet,
    observation: Observation,
    kind: PrimitiveKind,
    k: int,
    row: int,
    col: int,
    *,
    arms: tuple[str, ...] | None = None,
    pixels_override: np.ndarray | None = None,
    value: float | None = None,
    value_map: np.ndarray | None = None,
    info: Mapping[str, Any] | None = None,
) -> PrimitiveAction:
    """Decode the action at transformed pixel ``(k, row, col)`` into a :class:`PrimitiveAction`.

    Args:
        transforms: The transform set the maps were computed on.
        observation: The observation the transforms were applied to.
        kind: ``fling`` or ``pick_place``.
        k: Transform index.
        row: Row in the transformed image.
        col: Column in the transformed image.
        arms: Arm of each grasp; default: fling ``(left, right)``, pick-and-place the arm
            nearest to the pick.
        pixels_override: (2, 2) observation pixels replacing the decoded fling grasps (AOM).
        value: Value of the action.
        value_map: (H, W) value map in the observation frame.
        info: Extra JSON-serialisable diagnostics.

    """
    transformed = np.array([row, col], dtype=np.float64) + action_offsets_px(transforms, kind)
    original = transforms.to_original(k, transformed)
    if pixels_override is not None:
        original = np.asarray(pixels_override, dtype=np.float64).reshape(2, 2)
    camera, depth, mask = observation.camera, observation.depth, observation.mask
    transform = transforms.transforms[k]
    details = {"transformed_pixel": [int(k), int(row), int(col)], **dict(info or {})}
    if kind is PrimitiveKind.FLING:
        picks = pixels_to_world(camera, original, depth=depth, mask=mask)
        return PrimitiveAction(
            kind=kind,
            picks_world=picks,
            picks_pixel=original,
            arms=arms or ("left", "right"),
            rotation_rad=transform.rotation_rad,
            scale=transform.scale,
            transform_index=int(k),
            value=value,
            value_map=value_map,
            info=details,
        )
    pick = pixels_to_world(camera, original[:1], depth=depth, mask=mask)
    place = pixels_to_world(camera, original[1:])
    return PrimitiveAction(
        kind=kind,
        picks_world=pick,
        places_world=place,
        picks_pixel=original[:1],
        places_pixel=original[1:],
        arms=arms or (nearest_arm(pick[0]),),
        rotation_rad=transform.rotation_rad,
        scale=transform.scale,
        transform_index=int(k),
        value=value,
        value_map=value_map,
        info=details,
    )
