"""Spatial action masks (APS-Net, Appendix B): where in each transformed image an action is valid.

For transform ``k`` and transformed pixel ``p`` the action's points are mapped back exactly to
the observation (:mod:`garmentfw.spatial.actions`) and tested there:

- garment mask: p&p needs the pick on the garment (``m_g``); a fling needs its centre and both
  grasps on the garment (``m_g`` AND ``m_g`` shifted by ``+w`` AND by ``-w``);
- workspace mask: p&p needs one arm that reaches both pick and place (the union over the arms;
  the paper's shifted masks test the place only, we test both points); a fling needs the left
  grasp reached by one arm and the right grasp by the other, for either assignment (the paper's
  union of the two intersections), and ``|theta_k| <= 90 deg``;
- ``M_t = garment AND workspace``; invalid actions get ``-inf`` (:func:`apply_mask`).

Arm reach is an exact per-arm reachability map (H, W) bool of the observation image where the
simulator gives one (:attr:`Observation.reach_maps`), else a disc of radius
:attr:`ArmBase.reach_m` around the arm's base on the table plane. The arms come from the
observation (:attr:`Observation.arms`): :func:`observation_masks`.

Only the garment part changes between the steps of an episode: :func:`action_masks` caches the
reach part and the source pixel of every action point (:mod:`garmentfw.spatial.maskcache`) and
costs three array lookups per call; :func:`action_masks_reference` computes the same bits from
scratch (the oracle of the tests and the peer of ``garmentfw bench masks``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from garmentfw.camera import pixel_to_world
from garmentfw.spatial.actions import action_offsets_px, fling_arms
from garmentfw.spatial.maskcache import (
    BLOCK_TRANSFORMS,
    REACH_CACHE,
    SOURCE_CACHE,
    ReachMasks,
    SourceIndices,
    lookup_flat,
    reach_key,
    source_indices,
    transform_key,
)
from garmentfw.spatial.transforms import TransformSet
from garmentfw.spatial.warp import lookup_nearest
from garmentfw.types import ArmBase, CameraModel, FlingAssignments, Observation, PrimitiveKind

__all__ = [
    "ActionMasks",
    "action_masks",
    "action_masks_reference",
    "apply_mask",
    "observation_masks",
    "paper_reach_radius_px",
    "reach_map",
    "reach_maps_paper",
    "table_homography",
]


@dataclass(frozen=True, eq=False)
class ActionMasks:
    """Every mask of one observation under a transform set; arrays are (K, H, W) bool."""

    fling: np.ndarray
    """``M_t`` of the fling: garment AND workspace AND allowed rotation."""
    pick_place: np.ndarray
    """``M_t`` of pick-and-place: garment AND workspace."""
    garment_fling: np.ndarray
    """Fling garment mask ``m_g^f``: centre and both grasps on the garment."""
    garment_pick_place: np.ndarray
    """Pick-and-place garment mask ``m_g``: the pick on the garment."""
    workspace_fling: np.ndarray
    """Fling workspace mask ``m_w^f``: union of both arm assignments."""
    workspace_pick_place: np.ndarray
    """Pick-and-place workspace mask ``m_w^{p&p}``: union of both arms."""
    fling_ordered: np.ndarray
    """The first arm of :func:`fling_arms` (``left``) reaches the ``-w`` grasp and the second
    (``right``) the ``+w`` grasp."""
    fling_swapped: np.ndarray
    """The second arm reaches the ``-w`` grasp and the first the ``+w`` grasp."""
    pick_place_arms: Mapping[str, np.ndarray]
    """Arm name -> that arm reaches both pick and place."""

    def for_kind(self, kind: PrimitiveKind) -> np.ndarray:
        """``M_t`` of a primitive."""
        if kind is PrimitiveKind.FLING:
            return self.fling
        if kind is PrimitiveKind.PICK_PLACE:
            return self.pick_place
        raise ValueError(f"no spatial action mask for {kind}")

    def excluding(self, kind: PrimitiveKind, index: tuple[int, int, int]) -> ActionMasks:
        """These masks with one action, ``(transform, row, col)`` of ``kind``, made invalid."""
        mask = self.for_kind(kind).copy()
        mask[index] = False
        if kind is PrimitiveKind.FLING:
            return dataclasses.replace(self, fling=mask)
        return dataclasses.replace(self, pick_place=mask)


def paper_reach_radius_px(image_size: int, reach_m: float, *, table_width_m: float) -> int:
    """Compute the paper's ``r_pix = floor(D * r_d / w)`` (an image of D pixels spans the table).

    Args:
        image_size: Image width ``D``, pixels.
        reach_m: Arm reach ``r_d``, metres.
        table_width_m: Table width ``w`` that the image spans, metres (the paper: 1.53 m).

    """
    return math.floor(image_size * reach_m / table_width_m)


def reach_maps_paper(
    image_size: tuple[int, int], reach_m: float, *, table_width_m: float
) -> dict[str, np.ndarray]:
    """Draw the paper's pixel-space reach discs, for an image spanning exactly the table width.

    The paper's approximation: the arm bases (``left``, ``right``) sit at the middle of the left
    and right image edges (our arms face each other along x, which runs along the columns); the
    radius is :func:`paper_reach_radius_px`. Use :func:`reach_map` for the discs of a real
    camera and the simulator's arms.
    """
    height, width = image_size
    radius = paper_reach_radius_px(width, reach_m, table_width_m=table_width_m)
    rows, cols = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
    centre_row = (height - 1) / 2.0
    return {
        arm: (rows - centre_row) ** 2 + (cols - centre_col) ** 2 <= radius**2
        for arm, centre_col in (("left", -0.5), ("right", width - 0.5))
    }


def reach_map(camera: CameraModel, arms: Sequence[ArmBase]) -> dict[str, np.ndarray]:
    """Arm name -> (H, W) bool map of the observation pixels whose table point is within reach.

    Each arm's disc of radius :attr:`ArmBase.reach_m` around its base.
    """
    rows, cols = np.meshgrid(np.arange(camera.height), np.arange(camera.width), indexing="ij")
    world = pixel_to_world(camera, np.stack([rows, cols], -1).astype(np.float64))
    return {
        arm.name: np.hypot(world[..., 0] - arm.position_m[0], world[..., 1] - arm.position_m[1])
        <= arm.reach_m
        for arm in arms
    }


def _reach(
    camera: CameraModel,
    pixels: np.ndarray,
    arms: Sequence[ArmBase],
    reach_maps: Mapping[str, np.ndarray] | None,
) -> dict[str, np.ndarray]:
    """Arm name -> whether the arm reaches each pixel: its reach map if given, else its disc."""
    maps = reach_maps or {}
    reached: dict[str, np.ndarray] = {}
    table: tuple[np.ndarray, np.ndarray] | None = None
    for arm in arms:
        if arm.name in maps:
            reached[arm.name] = lookup_nearest(np.asarray(maps[arm.name], bool), pixels, fill=False)
            continue
        if table is None:
            h = table_homography(camera)
            col, row = pixels[..., 1], pixels[..., 0]
            w = h[2, 0] * col + h[2, 1] * row + h[2, 2]
            table = ((h[0, 0] * col + h[0, 1] * row + h[0, 2]) / w,
                     (h[1, 0] * col + h[1, 1] * row + h[1, 2]) / w)
        bx, by = arm.position_m[:2]
        reached[arm.name] = (table[0] - bx) ** 2 + (table[1] - by) ** 2 <= arm.reach_m**2
    return reached


def table_homography(camera: CameraModel, *, plane_z_m: float = 0.0) -> np.ndarray:
    """3x3 ``H`` with ``(x, y) = (H q)[:2] / (H q)[2]`` for ``q = (col, row, 1)``.

    The same mapping as :func:`garmentfw.camera.pixel_to_world` onto the plane
    ``z = plane_z_m``, written as one projective map so that millions of pixels cost a few
    array operations.
    """
    rotation = np.asarray(camera.world_from_camera, np.float64)[:3, :3]
    origin = np.asarray(camera.world_from_camera, np.float64)[:3, 3]
    m = rotation @ np.linalg.inv(np.asarray(camera.intrinsics, np.float64))  # ray directions
    lift = plane_z_m - origin[2]
    return np.stack([origin[0] * m[2] + lift * m[0], origin[1] * m[2] + lift * m[1], m[2]])


def observation_masks(
    transforms: TransformSet, observation: Observation, *,
    fling_assignments: FlingAssignments = FlingAssignments.BOTH,
) -> ActionMasks:
    """All spatial action masks of an observation, with the arms and reach maps it carries.

    :func:`action_masks` on the observation's garment mask, camera, :attr:`Observation.arms`
    and :attr:`Observation.reach_maps`.
    """
    return action_masks(
        transforms,
        observation.mask,
        observation.camera,
        arms=observation.arms,
        reach_maps=observation.reach_maps or None,
        fling_assignments=fling_assignments,
    )


def action_masks(
    transforms: TransformSet,
    garment_mask: np.ndarray,
    camera: CameraModel,
    *,
    arms: Sequence[ArmBase],
    reach_maps: Mapping[str, np.ndarray] | None = None,
    fling_assignments: FlingAssignments = FlingAssignments.BOTH,
) -> ActionMasks:
    """All spatial action masks of one observation.

    The reach part is cached per transform set, camera, arms and reach-map content, and the
    source pixel of every action point per transform set (:mod:`garmentfw.spatial.maskcache`),
    so a call that hits the cache does three lookups into ``garment_mask``. The result equals
    :func:`action_masks_reference` bit for bit; every array is the caller's own.

    Args:
        transforms: The transform set.
        garment_mask: (H, W) bool garment mask of the observation.
        camera: The observation camera (pixels -> table points for the reach discs).
        arms: The arms (:attr:`Observation.arms`); flings need two. An arm reaches the disc of
            radius ``reach_m`` around its base unless ``reach_maps`` has a map for it.
        reach_maps: Arm name -> exact (H, W) bool reachability of observation pixels (e.g. from
            the simulator's inverse kinematics); replaces that arm's disc.
        fling_assignments: :class:`~garmentfw.types.FlingAssignments` (or its value).

    """
    garment_mask, fling_assignments = _checked(transforms, garment_mask, fling_assignments)
    sources, reach = _cached_parts(transforms, camera, arms, reach_maps)
    garment_pp = lookup_flat(garment_mask, sources.pick)
    garment_fling = lookup_flat(garment_mask, sources.left)
    garment_fling &= lookup_flat(garment_mask, sources.right)
    garment_fling &= garment_pp
    ordered = reach.fling_ordered.copy()
    swapped = (reach.fling_swapped.copy() if fling_assignments is FlingAssignments.BOTH
               else np.zeros_like(garment_pp))
    return ActionMasks(
        fling=garment_fling & reach.fling_allowed[fling_assignments],
        pick_place=garment_pp & reach.workspace_pick_place,
        garment_fling=garment_fling,
        garment_pick_place=garment_pp,
        workspace_fling=ordered | swapped,
        workspace_pick_place=reach.workspace_pick_place.copy(),
        fling_ordered=ordered,
        fling_swapped=swapped,
        pick_place_arms={arm: mask.copy() for arm, mask in reach.pick_place_arms.items()},
    )


def _checked(
    transforms: TransformSet, garment_mask: np.ndarray, fling_assignments: FlingAssignments | str
) -> tuple[np.ndarray, FlingAssignments]:
    """The garment mask as bool and the fling assignment mode as a member, after checking both."""
    try:
        mode = FlingAssignments[str(fling_assignments)]
    except KeyError:
        raise ValueError(f"fling_assignments must be one of {', '.join(FlingAssignments)}, "
                         f"got {fling_assignments!r}") from None
    garment_mask = np.asarray(garment_mask, bool)
    if garment_mask.shape != tuple(transforms.image_size):
        raise ValueError(
            f"mask {garment_mask.shape} does not match the transform set {transforms.image_size}"
        )
    return garment_mask, mode


def _cached_parts(
    transforms: TransformSet,
    camera: CameraModel,
    arms: Sequence[ArmBase],
    reach_maps: Mapping[str, np.ndarray] | None,
) -> tuple[SourceIndices, ReachMasks]:
    """The cached source indices and reach masks, computed and stored on a miss."""
    transforms_key = transform_key(transforms)
    key = reach_key(transforms_key, camera, arms, reach_maps)
    sources, reach = SOURCE_CACHE.get(transforms_key), REACH_CACHE.get(key)
    if sources is None or reach is None:
        points = _action_points(transforms)
        if sources is None:
            sources = source_indices(points, transforms.image_size)
            SOURCE_CACHE.put(transforms_key, sources)
        if reach is None:
            reach = _reach_masks(transforms, camera, arms, reach_maps, points)
            REACH_CACHE.put(key, reach)
    return sources, reach


def _action_points(transforms: TransformSet) -> dict[str, np.ndarray]:
    """Point name -> (K, H, W, 2) float observation pixels of that point of every action.

    Names: ``pick``, ``place`` (pick-and-place), ``left``, ``right`` (fling grasps).
    """
    height, width = transforms.image_size
    rows, cols = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
    grid = np.stack([rows, cols], -1).astype(np.float64)[None]  # (1, H, W, 2) transformed pixels
    k = np.arange(len(transforms))[:, None, None]
    points = {}
    for names, kind in ((("pick", "place"), PrimitiveKind.PICK_PLACE),
                        (("left", "right"), PrimitiveKind.FLING)):
        for name, offset in zip(names, action_offsets_px(transforms, kind), strict=True):
            points[name] = transforms.to_original(k, grid + offset)
    return points


def _reach_masks(
    transforms: TransformSet,
    camera: CameraModel,
    arms: Sequence[ArmBase],
    reach_maps: Mapping[str, np.ndarray] | None,
    points: Mapping[str, np.ndarray],
) -> ReachMasks:
    """The reach part of the masks from the action points of :func:`_action_points`."""
    reached = {name: _reach_by_blocks(camera, pixels, arms, reach_maps)
               for name, pixels in points.items()}
    pick, place, left, right = (reached[name] for name in ("pick", "place", "left", "right"))
    nowhere = np.zeros(points["pick"].shape[:-1], bool)
    pp_arms = {arm: pick[arm] & place[arm] for arm in pick}
    workspace_pp = np.logical_or.reduce([nowhere, *pp_arms.values()])
    ordered, swapped = nowhere, nowhere  # a fling needs two arms
    if len(arms) >= 2:
        first, second = fling_arms(arms)
        ordered, swapped = left[first] & right[second], left[second] & right[first]
    rotation_ok = transforms.fling_allowed[:, None, None]
    allowed = {"both": (ordered | swapped) & rotation_ok, "ordered": ordered & rotation_ok}
    for array in (workspace_pp, ordered, swapped, *pp_arms.values(), *allowed.values()):
        array.flags.writeable = False  # shared by every call that hits the cache
    return ReachMasks(pick_place_arms=pp_arms, workspace_pick_place=workspace_pp,
                      fling_ordered=ordered, fling_swapped=swapped, fling_allowed=allowed)


def _reach_by_blocks(
    camera: CameraModel,
    pixels: np.ndarray,
    arms: Sequence[ArmBase],
    reach_maps: Mapping[str, np.ndarray] | None,
) -> dict[str, np.ndarray]:
    """:func:`_reach` of (K, H, W, 2) pixels, evaluated on blocks of transforms.

    The same bits (every operation is per pixel) at about half the time: each block's
    temporaries stay in the CPU caches.
    """
    blocks = [_reach(camera, pixels[start:start + BLOCK_TRANSFORMS], arms, reach_maps)
              for start in range(0, len(pixels), BLOCK_TRANSFORMS)]
    return {arm: np.concatenate([block[arm] for block in blocks]) for arm in blocks[0]}


def action_masks_reference(
    transforms: TransformSet,
    garment_mask: np.ndarray,
    camera: CameraModel,
    *,
    arms: Sequence[ArmBase],
    reach_maps: Mapping[str, np.ndarray] | None = None,
    fling_assignments: FlingAssignments = FlingAssignments.BOTH,
) -> ActionMasks:
    """:func:`action_masks` computed from scratch, without caches: the oracle of its tests.

    Maps every action point of every transformed pixel back to the observation and looks up
    the garment mask and the reach there, as the module docstring says: a few hundred
    milliseconds for the 80 transforms of 128 x 128 of the ``standard`` set. The arguments are
    those of :func:`action_masks`.
    """
    garment_mask, fling_assignments = _checked(transforms, garment_mask, fling_assignments)
    height, width = transforms.image_size
    rows, cols = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
    grid = np.stack([rows, cols], -1).astype(np.float64)[None]  # (1, H, W, 2) transformed pixels
    k = np.arange(len(transforms))[:, None, None]

    def original(kind: PrimitiveKind) -> list[np.ndarray]:
        return [
            transforms.to_original(k, grid + offset)
            for offset in action_offsets_px(transforms, kind)
        ]

    def reach(pixels: np.ndarray) -> dict[str, np.ndarray]:
        return _reach(camera, pixels, arms, reach_maps)

    def on_garment(pixels: np.ndarray) -> np.ndarray:
        return lookup_nearest(garment_mask, pixels, fill=False)

    pick, place = original(PrimitiveKind.PICK_PLACE)
    left, right = original(PrimitiveKind.FLING)
    reach_pick, reach_place = reach(pick), reach(place)
    reach_left, reach_right = reach(left), reach(right)

    garment_pp = on_garment(pick)
    garment_fling = garment_pp & on_garment(left) & on_garment(right)
    pp_arms = {arm: reach_pick[arm] & reach_place[arm] for arm in reach_pick}
    nowhere = np.zeros_like(garment_pp)
    workspace_pp = np.logical_or.reduce([nowhere, *pp_arms.values()])
    if len(arms) >= 2:
        first, second = fling_arms(arms)
        ordered = reach_left[first] & reach_right[second]
        swapped = reach_left[second] & reach_right[first]
    else:  # a fling needs two arms
        ordered, swapped = nowhere, nowhere
    if fling_assignments is FlingAssignments.ORDERED:
        swapped = np.zeros_like(swapped)
    workspace_fling = ordered | swapped
    rotation_ok = transforms.fling_allowed[:, None, None]
    return ActionMasks(
        fling=garment_fling & workspace_fling & rotation_ok,
        pick_place=garment_pp & workspace_pp,
        garment_fling=garment_fling,
        garment_pick_place=garment_pp,
        workspace_fling=workspace_fling,
        workspace_pick_place=workspace_pp,
        fling_ordered=ordered,
        fling_swapped=swapped,
        pick_place_arms=pp_arms,
    )


def apply_mask(values: Any, mask: Any) -> Any:
    """Values where ``mask`` holds, ``-inf`` elsewhere (NumPy arrays or torch tensors)."""
    if hasattr(values, "masked_fill"):  # torch
        import torch

        mask_t = torch.as_tensor(mask, device=values.device, dtype=torch.bool)
        return values.masked_fill(~mask_t, float("-inf"))
    return np.where(
        np.asarray(mask, bool), np.asarray(values, dtype=np.float32), np.float32(-np.inf)
    )
