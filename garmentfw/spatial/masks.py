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

Arm reach is a disc of radius ``reach_m`` around each arm base on the table plane, or an exact
per-arm reachability map (H, W) bool of the observation image given by a simulator.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from garmentfw.camera import pixel_to_world
from garmentfw.spatial.actions import ARM_BASES_XY_M, action_offsets_px
from garmentfw.spatial.transforms import TransformSet
from garmentfw.spatial.warp import lookup_nearest
from garmentfw.types import CameraModel, PrimitiveKind

__all__ = [
    "ActionMasks",
    "action_masks",
    "apply_mask",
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
    """Left arm reaches the ``-w`` grasp and right arm the ``+w`` grasp."""
    fling_swapped: np.ndarray
    """Right arm reaches the ``-w`` grasp and left arm the ``+w`` grasp."""
    pick_place_arms: Mapping[str, np.ndarray]
    """Arm name -> that arm reaches both pick and place."""

    def for_kind(self, kind: PrimitiveKind) -> np.ndarray:
        """``M_t`` of a primitive."""
        if kind is PrimitiveKind.FLING:
            return self.fling
        if kind is PrimitiveKind.PICK_PLACE:
            return self.pick_place
        raise ValueError(f"no spatial action mask for {kind}")


def paper_reach_radius_px(image_size: int, reach_m: float, *, table_width_m: float = 1.53) -> int:
    """Compute the paper's ``r_pix = floor(D * r_d / w)`` (an image of D pixels spans the table)."""
    return math.floor(image_size * reach_m / table_width_m)


def reach_maps_paper(
    image_size: tuple[int, int], reach_m: float, *, table_width_m: float = 1.53
) -> dict[str, np.ndarray]:
    """Draw the paper's pixel-space reach discs, for an image spanning exactly the table width.

    The arm bases sit at the middle of the left and right image edges (our arms face each other
    along x, which runs along the columns); the radius is :func:`paper_reach_radius_px`. Use
    :func:`reach_map` for the exact discs of a real camera.
    """
    height, width = image_size
    radius = paper_reach_radius_px(width, reach_m, table_width_m=table_width_m)
    rows, cols = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
    centre_row = (height - 1) / 2.0
    return {
        arm: (rows - centre_row) ** 2 + (cols - centre_col) ** 2 <= radius**2
        for arm, centre_col in (("left", -0.5), ("right", width - 0.5))
    }


def reach_map(
    camera: CameraModel,
    reach_m: float,
    *,
    arm_bases_xy_m: Mapping[str, tuple[float, float]] = ARM_BASES_XY_M,
) -> dict[str, np.ndarray]:
    """Per-arm (H, W) bool maps of the observation pixels whose table point is within reach."""
    rows, cols = np.meshgrid(np.arange(camera.height), np.arange(camera.width), indexing="ij")
    world = pixel_to_world(camera, np.stack([rows, cols], -1).astype(np.float64))
    return {
        arm: np.hypot(world[..., 0] - bx, world[..., 1] - by) <= reach_m
        for arm, (bx, by) in arm_bases_xy_m.items()
    }


def _reach(
    camera: CameraModel,
    pixels: np.ndarray,
    reach_m: float,
    arm_bases_xy_m: Mapping[str, tuple[float, float]],
    reach_maps: Mapping[str, np.ndarray] | None,
) -> dict[str, np.ndarray]:
    if reach_maps is not None:
        return {
            arm: lookup_nearest(np.asarray(m, bool), pixels, fill=False)
            for arm, m in reach_maps.items()
        }
    h = table_homography(camera)
    col, row = pixels[..., 1], pixels[..., 0]
    w = h[2, 0] * col + h[2, 1] * row + h[2, 2]
    x = (h[0, 0] * col + h[0, 1] * row + h[0, 2]) / w
    y = (h[1, 0] * col + h[1, 1] * row + h[1, 2]) / w
    return {
        arm: (x - bx) ** 2 + (y - by) ** 2 <= reach_m**2 for arm, (bx, by) in arm_bases_xy_m.items()
    }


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


def action_masks(
    transforms: TransformSet,
    garment_mask: np.ndarray,
    camera: CameraModel,
    *,
    reach_m: float = 0.85,
    arm_bases_xy_m: Mapping[str, tuple[float, float]] = ARM_BASES_XY_M,
    reach_maps: Mapping[str, np.ndarray] | None = None,
    fling_assignments: str = "both",
) -> ActionMasks:
    """All spatial action masks of one observation.

    Args:
        transforms: The transform set.
        garment_mask: (H, W) bool garment mask of the observation.
        camera: The observation camera (pixels -> table points for the reach discs).
        reach_m: Reach radius ``r_d`` of each arm on the table plane, metres.
        arm_bases_xy_m: Arm name -> base (x, y) on the table, metres; must hold ``left`` and
            ``right``.
        reach_maps: Arm name -> exact (H, W) bool reachability of observation pixels (e.g. from
            the simulator's inverse kinematics); replaces the discs when given.
        fling_assignments: ``both`` (the paper: either arm may take either grasp) or ``ordered``
            (the left arm takes the ``-w`` grasp only).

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
        return _reach(camera, pixels, reach_m, arm_bases_xy_m, reach_maps)

    def on_garment(pixels: np.ndarray) -> np.ndarray:
        return lookup_nearest(garment_mask, pixels, fill=False)

    pick, place = original(PrimitiveKind.PICK_PLACE)
    left, right = original(PrimitiveKind.FLING)
    reach_pick, reach_place = reach(pick), reach(place)
    reach_left, reach_right = reach(left), reach(right)

    garment_pp = on_garment(pick)
    garment_fling = garment_pp & on_garment(left) & on_garment(right)
    pp_arms = {arm: reach_pick[arm] & reach_place[arm] for arm in reach_pick}
    workspace_pp = np.logical_or.reduce(list(pp_arms.values()))
    ordered = reach_left["left"] & reach_right["right"]
    swapped = reach_left["right"] & reach_right["left"]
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
