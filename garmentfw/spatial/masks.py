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
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from garmentfw.camera import pixel_to_world
from garmentfw.spatial.actions import action_offsets_px, fling_arms
from garmentfw.spatial.transforms import TransformSet
from garmentfw.spatial.warp import lookup_nearest
from garmentfw.types import ArmBase, CameraModel, Observation, PrimitiveKind

__all__ = [
    "ActionMasks",
    "action_masks",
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
    transforms: TransformSet, observation: Observation, *, fling_assignments: str = "both"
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
    fling_assignments: str = "both",
) -> ActionMasks:
    """All spatial action masks of one observation.

    Args:
        transforms: The transform set.
        garment_mask: (H, W) bool garment mask of the observation.
        camera: The observation camera (pixels -> table points for the reach discs).
        arms: The arms (:attr:`Observation.arms`); flings need two. An arm reaches the disc of
            radius ``reach_m`` around its base unless ``reach_maps`` has a map for it.
        reach_maps: Arm name -> exact (H, W) bool reachability of observation pixels (e.g. from
            the simulator's inverse kinematics); replaces that arm's disc.
        fling_assignments: ``both`` (the paper: either arm may take either grasp) or ``ordered``
            (the first arm of :func:`fling_arms` takes the ``-w`` grasp only).

    """
    if fling_assignments not in ("both", "ordered"):
        raise ValueError(
            f"fling_assignments must be 'both' or 'ordered', got {fling_assignments!r}"
        )
    garment_mask = np.asarray(garment_mask, bool)
    if garment_mask.shape != tuple(transforms.image_size):
        raise ValueError(
            f"mask {garment_mask.shape} does not match the transform set {transforms.image_size}"
        )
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
    if fling_assignments == "ordered":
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
