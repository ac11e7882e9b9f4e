"""A spatial-action-map action (primitive, transform, pixel) to and from a world action.

Decoding is the selection step of every learned policy (:func:`garmentfw.spatial.select_action`)
after its argmax: the transformed pixel maps back to the observation, the arms are assigned by
:func:`garmentfw.spatial.arms_for` from the spatial action masks, and
:func:`garmentfw.spatial.decode_action` gives the world points (metres, on the cloth's top
surface where the pixel lies on the garment). No Action Optimized Module: an APS-Net-style
shoulder snap is a policy's choice, not the action space's.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from garmentfw.errors import MalformedActionError
from garmentfw.spatial import (
    ActionMasks,
    TransformSet,
    arms_for,
    decode_action,
    encode_action,
    pixels_to_world,
)
from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind

__all__ = ["ACTION_KEYS", "MapAction", "decode", "encode", "parse_action"]

ACTION_KEYS = ("primitive", "transform", "pixel")
"""Keys of an action of the environment's action space."""


@dataclass(frozen=True)
class MapAction:
    """One action of a spatial action map."""

    kind: PrimitiveKind
    """The primitive."""
    transform_index: int
    """Transform ``k`` of the transform set."""
    pixel: tuple[int, int]
    """(row, col) in transformed image ``k``, pixels."""

    @property
    def index(self) -> tuple[int, int, int]:
        """``(k, row, col)``: the action's index into a (K, H, W) mask or value map."""
        return (self.transform_index, *self.pixel)

    def valid(self, masks: ActionMasks) -> bool:
        """The action lies inside ``M_t`` (:meth:`ActionMasks.for_kind`)."""
        return bool(masks.for_kind(self.kind)[self.index])


def _integer(value: Any, what: str) -> int:
    array = np.asarray(value)
    if array.shape != () or not np.issubdtype(array.dtype, np.integer):
        raise MalformedActionError(f"action {what} = {value!r} must be one integer")
    return int(array)


def parse_action(action: Mapping[str, Any], kinds: Sequence[PrimitiveKind],
                 transforms: TransformSet) -> MapAction:
    """The :class:`MapAction` of a value of the action space.

    Raises:
        MalformedActionError: Other keys than :data:`ACTION_KEYS`, or an index out of range.

    """
    if not isinstance(action, Mapping) or set(action) != set(ACTION_KEYS):
        got = sorted(action) if isinstance(action, Mapping) else type(action).__name__
        raise MalformedActionError(f"an action is a dict with keys {list(ACTION_KEYS)}, got {got}; "
                                   "sample one with env.action_space.sample()")
    primitive = _integer(action["primitive"], "primitive")
    k = _integer(action["transform"], "transform")
    pixel = np.asarray(action["pixel"])
    height, width = transforms.image_size
    if pixel.shape != (2,) or not np.issubdtype(pixel.dtype, np.integer):
        raise MalformedActionError(f"action pixel = {action['pixel']!r} must be two integers (row, col)")
    row, col = int(pixel[0]), int(pixel[1])
    if not 0 <= primitive < len(kinds):
        raise MalformedActionError(f"action primitive = {primitive} must lie in 0..{len(kinds) - 1} "
                                   f"({', '.join(kinds)})")
    if not 0 <= k < len(transforms):
        raise MalformedActionError(f"action transform = {k} must lie in 0..{len(transforms) - 1}")
    if not (0 <= row < height and 0 <= col < width):
        raise MalformedActionError(f"action pixel = ({row}, {col}) lies outside the {height} x {width} map")
    return MapAction(kinds[primitive], k, (row, col))


def decode(transforms: TransformSet, observation: Observation, masks: ActionMasks,
           action: MapAction) -> PrimitiveAction:
    """The world action of ``action`` on ``observation``, as a value-map policy decodes its argmax.

    Its ``info`` holds ``transformed_pixel`` ``[k, row, col]`` and ``policy: gym``.
    """
    k, row, col = action.index
    pick_px = transforms.to_original(k, np.array([row, col], dtype=np.float64))
    pick_world = pixels_to_world(observation.camera, pick_px[None])[0]
    arms = arms_for(action.kind, masks, k, row, col, pick_world, observation.arms)
    return decode_action(transforms, observation, action.kind, k, row, col, arms=arms,
                         info={"policy": "gym"})


def encode(transforms: TransformSet, kinds: Sequence[PrimitiveKind], action: PrimitiveAction,
           observation: Observation) -> dict[str, Any]:
    """The value of the action space nearest to a world action (e.g. a garmentfw policy's).

    Exact for an action decoded on the same transform set; otherwise the nearest action
    (:func:`garmentfw.spatial.encode_action`).

    Raises:
        MalformedActionError: The action's primitive is none of ``kinds``.

    """
    if action.kind not in kinds:
        raise MalformedActionError(f"a {action.kind} action is not in this env's primitives "
                                   f"({', '.join(kinds)})")
    nearest = encode_action(transforms, action, observation.camera)
    return {"primitive": np.int64(list(kinds).index(action.kind)),
            "transform": np.int64(nearest.transform_index),
            "pixel": np.array(nearest.pixel, np.int64)}
