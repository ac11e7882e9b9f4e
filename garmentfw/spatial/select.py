"""The selection step shared by every spatial-action-map policy (APS-Net, FlingBot, Cloth Funnels).

Given per-primitive value maps over a transform set: mask each with ``M_t`` (``-inf`` where
invalid), take each primitive's maximum, choose the primitive with the larger maximum (fling
only when strictly larger, as in the paper), take the argmax ``(k, row, col)`` and decode it
into a :class:`garmentfw.types.PrimitiveAction` (optionally through the AOM).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from garmentfw.errors import NoValidActionError
from garmentfw.spatial.actions import decode_action, fling_arms, nearest_arm, pixels_to_world
from garmentfw.spatial.aom import AOM_THRESHOLD_PX, optimize_fling_points
from garmentfw.spatial.masks import ActionMasks, apply_mask
from garmentfw.spatial.transforms import TransformSet
from garmentfw.spatial.warp import lookup_nearest
from garmentfw.types import ArmBase, Observation, PrimitiveAction, PrimitiveKind

__all__ = ["NoValidActionError", "arms_for", "sample_valid_action", "select_action",
           "value_map_to_observation"]


def _numpy(values: Any) -> np.ndarray:
    if hasattr(values, "detach"):  # torch tensor, any device
        values = values.detach().float().cpu().numpy()
    return np.asarray(values, dtype=np.float32)


def value_map_to_observation(transforms: TransformSet, k: int, value_map: np.ndarray) -> np.ndarray:
    """Resample transform ``k``'s (H, W) map (nearest) into the observation frame.

    Original pixels that fall outside the transformed image get ``-inf``.
    """
    height, width = transforms.image_size
    rows, cols = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
    where = transforms.to_transformed(k, np.stack([rows, cols], -1).astype(np.float64))
    return lookup_nearest(np.asarray(value_map, np.float32), where, fill=-np.inf)


def arms_for(
    kind: PrimitiveKind,
    masks: ActionMasks | None,
    k: int,
    row: int,
    col: int,
    pick_world: np.ndarray,
    arms: Sequence[ArmBase],
) -> tuple[str, ...]:
    """Assign arms to a valid action.

    Flings keep the first arm of :func:`fling_arms` (``left``) on the ``-w`` grasp unless only
    the swapped assignment is reachable; p&p uses the arm that reaches, the nearer one when
    both do. ``arms`` are the observation's (:attr:`Observation.arms`).
    """
    if kind is PrimitiveKind.FLING:
        first, second = fling_arms(arms)
        if (
            masks is not None
            and not masks.fling_ordered[k, row, col]
            and masks.fling_swapped[k, row, col]
        ):
            return (second, first)
        return (first, second)
    if masks is not None:
        able = [arm for arm in arms if arm.name in masks.pick_place_arms
                and masks.pick_place_arms[arm.name][k, row, col]]
        if able:
            return (nearest_arm(pick_world, able),)
    return (nearest_arm(pick_world, arms),)


def select_action(
    transforms: TransformSet,
    observation: Observation,
    values: Mapping[PrimitiveKind, Any],
    *,
    masks: ActionMasks | None = None,
    shoulders_px: np.ndarray | None = None,
    aom_threshold_px: float = AOM_THRESHOLD_PX,
    info: Mapping[str, Any] | None = None,
) -> PrimitiveAction:
    """Choose and decode the best valid action.

    Args:
        transforms: The transform set the maps were computed on.
        observation: The observation the transforms were applied to.
        values: Primitive -> (K, H, W) value maps (NumPy or torch, any device).
        masks: The spatial action masks; without them only the fling rotation limit applies.
        shoulders_px: (2, 2) shoulder keypoints (row, col) of the observation for the AOM;
            None disables it.
        aom_threshold_px: AOM ``delta``, pixels.
        info: Extra diagnostics recorded in the action.

    Returns:
        The action; its :attr:`~garmentfw.types.PrimitiveAction.choice` holds the chosen
        transform, the value and the chosen transform's masked map in the observation frame.

    Raises:
        NoValidActionError: When every action is masked out.

    """
    masked: dict[PrimitiveKind, np.ndarray] = {}
    best: dict[PrimitiveKind, float] = {}
    for kind, raw in values.items():
        v = _numpy(raw)
        if v.shape != (len(transforms), *transforms.image_size):
            raise ValueError(
                f"{kind} values {v.shape} must be {(len(transforms), *transforms.image_size)}"
            )
        if masks is not None:
            v = apply_mask(v, masks.for_kind(kind))
        elif kind is PrimitiveKind.FLING:
            v = apply_mask(v, np.broadcast_to(transforms.fling_allowed[:, None, None], v.shape))
        masked[kind] = v
        best[kind] = float(v.max())
    if not best or max(best.values()) == -np.inf:
        raise NoValidActionError(
            "no valid action: every pixel of every value map is masked (is the garment inside the "
            "image and the arms' reach?)"
        )
    fling, pick = (
        best.get(PrimitiveKind.FLING, -np.inf),
        best.get(PrimitiveKind.PICK_PLACE, -np.inf),
    )
    kind = PrimitiveKind.FLING if fling > pick else PrimitiveKind.PICK_PLACE
    chosen = masked[kind]
    k, row, col = (int(i) for i in np.unravel_index(int(np.argmax(chosen)), chosen.shape))
    details: dict[str, Any] = {  # None for a primitive without a valid action (JSON has no inf)
        f"max_value_{key.value}": (val if np.isfinite(val) else None) for key, val in best.items()
    }
    details.update(info or {})
    override = None
    if kind is PrimitiveKind.FLING and shoulders_px is not None:
        grasps = transforms.to_original(
            k,
            np.array(
                [
                    [row, col - transforms.fling_half_width_px],
                    [row, col + transforms.fling_half_width_px],
                ]
            ),
        )
        snapped, applied = optimize_fling_points(
            grasps, shoulders_px, threshold_px=aom_threshold_px
        )
        details["aom_applied"] = applied
        if applied:
            override = snapped
    pick_px = transforms.to_original(k, np.array([row, col], dtype=np.float64))
    pick_world = pixels_to_world(observation.camera, pick_px[None])[0]
    return decode_action(
        transforms,
        observation,
        kind,
        k,
        row,
        col,
        arms=arms_for(kind, masks, k, row, col, pick_world, observation.arms),
        pixels_override=override,
        value=float(chosen[k, row, col]),
        value_map=value_map_to_observation(transforms, k, chosen[k]),
        info=details,
    )


def sample_valid_action(
    transforms: TransformSet,
    observation: Observation,
    masks: ActionMasks,
    order: Sequence[PrimitiveKind],
    rng: np.random.Generator,
    *,
    info: Mapping[str, Any] | None = None,
) -> PrimitiveAction:
    """A uniformly random valid action of the first primitive in ``order`` that has one.

    One draw from ``rng`` (the flat index among that primitive's valid actions).

    Raises:
        NoValidActionError: No primitive in ``order`` has a valid action.

    """
    for kind in order:
        valid = np.flatnonzero(masks.for_kind(kind))
        if valid.size:
            break
    else:
        raise NoValidActionError(
            "no valid fling or pick-and-place: the garment mask is empty or out of reach"
        )
    flat = int(valid[rng.integers(valid.size)])
    k, row, col = (int(i) for i in np.unravel_index(flat, masks.fling.shape))
    pick_px = transforms.to_original(k, np.array([row, col], dtype=np.float64))
    pick_world = pixels_to_world(observation.camera, pick_px[None])[0]
    return decode_action(
        transforms, observation, kind, k, row, col,
        arms=arms_for(kind, masks, k, row, col, pick_world, observation.arms), info=info,
    )
