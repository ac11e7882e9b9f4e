"""The ideal fold of a garment, made by geometry, and a fold's score against it.

No folder and no simulator makes the target: each fold step is a reflection of the step's
flap about its fold line, laid onto the layers below it. The steps are the folder's plan on the
garment's canonical flat pose (its picks and places, world metres):

- a step whose grasps move the same way (cosine of their moves above :data:`SAME_WAY`) has one
  fold line, through the midpoints of its pick-to-place moves (perpendicular to the mean move
  when it has one grasp or the midpoints coincide);
- a step whose grasps move different ways (the sleeves folded in from both sides) has a fold
  line per grasp, the perpendicular bisector of its pick and place.

The flap of a fold line is every particle on its picks' side. Reflected, the flap turns over:
its particles land at the mirror image of their x, y and in reverse stacking order, one cloth
thickness above the highest cloth that stays beneath their new place (within
:data:`FOOTPRINT_M`).

:func:`score_fold` compares a final state with the ideal fold over the garment's symmetries
(:func:`garmentfw.metrics.particle_symmetries`, so a garment folded face down scores as face
up) after the best table-plane rigid motion: the mean particle distance, and the IoU of their
top-down masks (the paper's real-world criterion: IoU above :data:`IOU_SUCCESS`), drawn
:data:`MASK_SCALE` times finer than the observation camera so that a folded garment a few
dozen pixels wide is not judged by its pixel edges.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.garments.raster import rasterize_triangles
from garmentfw.metrics import iou, particle_symmetries, symmetric_alignment
from garmentfw.types import CameraModel, PrimitiveAction

__all__ = ["FOOTPRINT_M", "IOU_SUCCESS", "MASK_SCALE", "SAME_WAY", "Crease", "FoldScore", "creases", "finer",
           "fold_mask", "ideal_fold", "score_fold"]

FOOTPRINT_M = 0.03
"""Cloth within this horizontal distance of a landing flap particle lies beneath it, metres."""
SAME_WAY = 0.5
"""Grasps whose moves have a cosine above this fold together about one line."""
MASK_SCALE = 4
"""The masks of :func:`score_fold` have this many pixels per observation pixel along each axis."""
IOU_SUCCESS = 0.8
"""A fold succeeds when its aligned top-down mask has an IoU above this with the ideal fold's
(the paper's real-world criterion)."""


@dataclass(frozen=True)
class Crease:
    """A fold line on the table and the side that folds over."""

    point_m: tuple[float, float]
    """A point of the line, world x, y in metres."""
    normal: tuple[float, float]
    """Unit normal of the line pointing into the flap (the picks' side)."""

    def flap(self, xy: np.ndarray) -> np.ndarray:
        """(N,) bool: which of the points ``xy`` (N, 2) metres lie on the flap's side."""
        return (np.asarray(xy, np.float64) - self.point_m) @ np.asarray(self.normal) > 0.0

    def reflect(self, xy: np.ndarray) -> np.ndarray:
        """The points ``xy`` (N, 2) mirrored about the line, metres."""
        n = np.asarray(self.normal)
        offset = (np.asarray(xy, np.float64) - self.point_m) @ n
        return np.asarray(xy, np.float64) - 2.0 * offset[:, None] * n


def _unit(v: np.ndarray) -> np.ndarray:
    length = float(np.linalg.norm(v))
    if length < 1e-9:
        raise ValueError("a fold step whose pick and place coincide has no fold line")
    return v / length


def creases(step: PrimitiveAction) -> tuple[Crease, ...]:
    """The fold lines of one fold step (see the module docstring)."""
    picks = np.asarray(step.picks_world, np.float64)[:, :2]
    places = np.asarray(step.places_world, np.float64)[:, :2]
    moves = places - picks
    mids = 0.5 * (picks + places)
    directions = [_unit(m) for m in moves]
    same_way = all(float(directions[0] @ d) > SAME_WAY for d in directions[1:])
    if not same_way:  # one fold line per grasp: the perpendicular bisector of its move
        return tuple(Crease(point_m=(float(m[0]), float(m[1])), normal=(float(-d[0]), float(-d[1])))
                     for m, d in zip(mids, directions, strict=True))
    mean = _unit(moves.mean(0))
    normal = -mean
    if len(mids) > 1 and np.linalg.norm(mids[-1] - mids[0]) > 1e-6:
        along = _unit(mids[-1] - mids[0])
        normal = np.array([-along[1], along[0]])
        normal = normal if normal @ mean < 0 else -normal  # into the picks' side
    centre = mids.mean(0)
    return (Crease(point_m=(float(centre[0]), float(centre[1])),
                   normal=(float(normal[0]), float(normal[1]))),)


def ideal_fold(flat_positions: np.ndarray, steps: Sequence[PrimitiveAction], *,
               thickness_m: float) -> np.ndarray:
    """(N, 3) particle positions of the ideal fold of ``flat_positions`` by ``steps``, metres.

    Args:
        flat_positions: (N, 3) the garment lying flat (the pose the steps were planned on).
        steps: The fold steps (picks and places in world metres), in order.
        thickness_m: Height of one cloth layer, metres.

    """
    positions = np.array(flat_positions, np.float64)
    for step in steps:
        for crease in creases(step):
            flap = crease.flap(positions[:, :2])
            if not flap.any():
                continue
            landing = crease.reflect(positions[flap, :2])
            beneath = _heights_beneath(landing, positions[~flap])
            flap_top = float(positions[flap, 2].max())
            positions[flap, 2] = beneath + thickness_m + (flap_top - positions[flap, 2])
            positions[flap, :2] = landing
    return positions


def _heights_beneath(xy: np.ndarray, below: np.ndarray, chunk: int = 512) -> np.ndarray:
    """(N,) the highest z of ``below`` (M, 3) near each point of ``xy`` (N, 2), metres.

    Near: within :data:`FOOTPRINT_M`; where nothing is, the lowest z of ``below`` (the table
    under the garment).
    """
    floor = float(below[:, 2].min()) if len(below) else 0.0
    heights = np.full(len(xy), floor)
    for start in range(0, len(xy), chunk):
        near = np.linalg.norm(xy[start:start + chunk, None] - below[None, :, :2], axis=2) < FOOTPRINT_M
        z = np.where(near, below[None, :, 2], -np.inf).max(1)
        heights[start:start + chunk] = np.maximum(heights[start:start + chunk], z)
    return heights


@dataclass(frozen=True)
class FoldScore:
    """A final state against its ideal fold (aligned, over the garment's symmetries)."""

    distance_m: float
    """Mean particle distance after the best rigid motion and relabelling, metres."""
    iou: float
    """IoU of the aligned state's top-down mask with the ideal fold's."""

    @property
    def success(self) -> bool:
        """The paper's real-world criterion: mask IoU above :data:`IOU_SUCCESS`."""
        return self.iou > IOU_SUCCESS


def score_fold(positions: np.ndarray, ideal: np.ndarray, flat_positions: np.ndarray,
               triangles: np.ndarray, camera: CameraModel, *,
               symmetries: tuple[np.ndarray, ...] | None = None,
               ideal_mask: np.ndarray | None = None) -> FoldScore:
    """Score ``positions`` (N, 3) against ``ideal`` (N, 3), metres.

    ``flat_positions`` (the canonical flat pose) gives the garment's symmetries, ``triangles``
    (M, 3) and ``camera`` (the top-down observation camera) the masks. ``symmetries`` and
    ``ideal_mask`` (:func:`fold_mask` of ``ideal``), when given, are used instead of computing
    them again (a target scored many times).
    """
    if symmetries is None:
        symmetries = particle_symmetries(flat_positions)
    alignment = symmetric_alignment(positions, ideal, symmetries)
    ours = fold_mask(alignment.apply(positions), triangles, camera)
    theirs = fold_mask(ideal, triangles, camera) if ideal_mask is None else ideal_mask
    return FoldScore(distance_m=alignment.distance_m, iou=iou(ours, theirs))


def fold_mask(positions: np.ndarray, triangles: np.ndarray, camera: CameraModel) -> np.ndarray:
    """The top-down mask of ``positions`` (N, 3) metres, :data:`MASK_SCALE` times finer than ``camera``."""
    fine = finer(camera, MASK_SCALE)
    return rasterize_triangles(world_to_pixel(fine, positions), triangles, (fine.height, fine.width))


def finer(camera: CameraModel, scale: int) -> CameraModel:
    """The same camera with ``scale`` times the pixels along each axis (pixel centres at integers)."""
    k = np.array(camera.intrinsics, np.float64)
    k[0, 0] *= scale
    k[1, 1] *= scale
    k[0, 2] = scale * (k[0, 2] + 0.5) - 0.5
    k[1, 2] = scale * (k[1, 2] + 0.5) - 0.5
    return dataclasses.replace(camera, width=camera.width * scale, height=camera.height * scale,
                               intrinsics=k)
