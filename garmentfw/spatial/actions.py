"""APS-Net action decoding: a transformed-image pixel -> grasp/place pixels -> world points.

In transform ``k`` the action at pixel ``(row, col)`` with half-width ``w`` and place distance
``d`` (both in transformed pixels, from the :class:`TransformSet`) is

- fling: grasps ``(row, col - w)`` (left arm) and ``(row, col + w)`` (right arm), the paper's
  ``(x, y -+ w)`` with the grasp axis along our columns (the axis between the arm bases);
- pick-and-place: pick ``(row, col)``, place ``(row, col + d)``.

Mapped back, the fling's grasp axis and the place displacement point along the world angle
``theta_k`` (from +x towards +y); for ``|theta_k| <= 90 deg`` the ``-w`` grasp has the smaller
world x, so the arm whose base has the smaller x (``left``, :func:`fling_arms`) takes it.

Arm choice reads the arms from the observation (:attr:`garmentfw.types.Observation.arms`),
where the simulator reports them.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from garmentfw.camera import pixel_to_world, world_to_pixel
from garmentfw.errors import GarmentfwError
from garmentfw.spatial.transforms import TransformSet
from garmentfw.spatial.warp import lookup_nearest
from garmentfw.types import (
    ArmBase,
    CameraModel,
    Observation,
    PrimitiveAction,
    PrimitiveKind,
    SpatialChoice,
)

__all__ = [
    "EncodedAction",
    "action_offsets_px",
    "decode_action",
    "encode_action",
    "fling_arms",
    "nearest_arm",
    "pixels_to_world",
]


def _known(arms: Iterable[ArmBase], need: int) -> list[ArmBase]:
    arms = list(arms)
    if len(arms) < need:
        raise GarmentfwError(
            f"choosing arms needs {need} arm base(s), the observation carries {len(arms)}: its "
            "simulator must report its arms in Observation.arms (or name the arms in the action)"
        )
    return arms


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


def nearest_arm(point_world: np.ndarray, arms: Iterable[ArmBase]) -> str:
    """Name of the arm whose base is horizontally nearest to a world point (ties: the first).

    Raises:
        GarmentfwError: When ``arms`` is empty (the observation carries no arm bases).

    """
    known = _known(arms, 1)
    distances = [arm.distance_xy_m(point_world) for arm in known]
    return known[int(np.argmin(distances))].name


def fling_arms(arms: Iterable[ArmBase]) -> tuple[str, str]:
    """The fling's arm pair: the base with the smallest x first, the largest x second.

    The first takes the grasp with the smaller world x (the ``-w`` grasp of the action maps).

    Raises:
        GarmentfwError: When fewer than two arms are given.

    """
    known = sorted(_known(arms, 2), key=lambda arm: arm.position_m[0])
    return known[0].name, known[-1].name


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
        arms: Arm of each grasp; default: fling :func:`fling_arms`, pick-and-place the arm
            nearest to the pick (both from ``observation.arms``).
        pixels_override: (2, 2) observation pixels replacing the decoded fling grasps (AOM).
        value: Value of the action (:attr:`SpatialChoice.value`).
        value_map: (H, W) value map in the observation frame (:attr:`SpatialChoice.value_map`).
        info: Extra JSON-serialisable diagnostics.

    Returns:
        The action, with the transform, value and value map in its
        :attr:`~garmentfw.types.PrimitiveAction.choice`.

    """
    transformed = np.array([row, col], dtype=np.float64) + action_offsets_px(transforms, kind)
    original = transforms.to_original(k, transformed)
    if pixels_override is not None:
        original = np.asarray(pixels_override, dtype=np.float64).reshape(2, 2)
    camera, depth, mask = observation.camera, observation.depth, observation.mask
    transform = transforms.transforms[k]
    choice = SpatialChoice(transform_index=int(k), rotation_rad=transform.rotation_rad,
                           scale=transform.scale, value=value, value_map=value_map)
    details = {"transformed_pixel": [int(k), int(row), int(col)], **dict(info or {})}
    if kind is PrimitiveKind.FLING:
        picks = pixels_to_world(camera, original, depth=depth, mask=mask)
        return PrimitiveAction(
            kind=kind,
            picks_world=picks,
            picks_pixel=original,
            arms=arms or fling_arms(observation.arms),
            choice=choice,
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
        arms=arms or (nearest_arm(pick[0], observation.arms),),
        choice=choice,
        info=details,
    )


@dataclass(frozen=True)
class EncodedAction:
    """The action of a transform set nearest to a given action (:func:`encode_action`)."""

    transform_index: int
    """Transform ``k``."""
    pixel: tuple[int, int]
    """(row, col) in transformed image ``k``, pixels."""
    error_px: float
    """Largest distance between a point of the given action and the same point decoded from
    ``(k, row, col)``, observation pixels."""


def encode_action(transforms: TransformSet, action: PrimitiveAction,
                  camera: CameraModel | None = None) -> EncodedAction:
    """The ``(k, row, col)`` of ``transforms`` whose decoded points lie nearest the action's.

    The inverse of :func:`decode_action`, for actions not chosen on this transform set (a
    scripted policy, another policy's transform set, a human demonstration): every transform
    is tried (flings only those :attr:`TransformSet.fling_allowed`, with either grasp first),
    the pixel is the rounded least-squares fit, and the transform with the smallest largest
    point error wins. Pixels are the action's ``picks_pixel`` / ``places_pixel``, else its
    world points projected through ``camera``.

    Raises:
        ValueError: Not a fling or a pick-and-place, or no pixels and no camera.

    """
    points = _action_pixels(action, camera)
    offsets = action_offsets_px(transforms, action.kind)
    candidates = [points, points[::-1]] if action.kind is PrimitiveKind.FLING else [points]
    allowed = (transforms.fling_allowed if action.kind is PrimitiveKind.FLING
               else np.ones(len(transforms), bool))
    height, width = transforms.image_size
    best = EncodedAction(0, (0, 0), np.inf)
    for k in np.flatnonzero(allowed):
        for target in candidates:
            centre = np.rint((transforms.to_transformed(int(k), target) - offsets).mean(0))
            centre = np.clip(centre, 0, [height - 1, width - 1])
            decoded = transforms.to_original(int(k), centre + offsets)
            error = float(np.linalg.norm(decoded - target, axis=1).max())
            if error < best.error_px:
                best = EncodedAction(int(k), (int(centre[0]), int(centre[1])), error)
    return best


def _action_pixels(action: PrimitiveAction, camera: CameraModel | None) -> np.ndarray:
    """(2, 2) observation pixels of a fling's grasps, or of a pick-and-place's pick and place."""
    if action.kind not in (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE):
        raise ValueError(f"spatial action maps encode fling and pick_place, not {action.kind}")
    pixels = [action.picks_pixel, action.places_pixel]
    worlds = [action.picks_world, action.places_world]
    parts = []
    for pixel, world in zip(pixels, worlds, strict=True):
        if pixel is not None:
            parts.append(np.asarray(pixel, np.float64).reshape(-1, 2))
        elif world is not None:
            if camera is None:
                raise ValueError("the action has no pixels; give the camera to project its points")
            parts.append(world_to_pixel(camera, np.asarray(world, np.float64)).reshape(-1, 2))
    points = np.concatenate(parts) if parts else np.zeros((0, 2))
    if points.shape != (2, 2):
        raise ValueError(f"a {action.kind} encodes from 2 points, the action has {len(points)}")
    return points
