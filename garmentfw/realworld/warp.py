"""The real camera's RGB-D images -> the policy's top-down view, through the depth.

Every real pixel with a depth is back-projected to its world point (metres) and projected into
the top-down camera; each top-down pixel keeps the samples that reach it and lie within
``surface_tolerance_m`` of the nearest one to the top-down camera (a z-buffer that keeps the
top surface and averages it over the pixel's footprint): colour and depth are their means,
the mask their majority. A point keeps its height, so a garment lifted off the table lands
where the top-down camera sees it, not where its ray meets the table (a table-plane homography
would shift a 5 cm high fold by 5 cm x tan(tilt): 3 pixels at 35 degrees).

Top-down pixels no real pixel reached are holes: surfaces the real camera does not see
(behind a fold, outside its view) or sampled too sparsely. Holes next to reached pixels (up to
``fill_radius_px`` away) take the mean of their reached neighbours; the rest are bare table
(mask off, the table plane's depth, the median colour of the reached table pixels).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from garmentfw.camera import pixel_to_world, world_to_pixel
from garmentfw.types import CameraModel
from garmentfw.validation import at_least, positive, validate

__all__ = ["TopDownView", "WarpSettings", "table_depth_m", "warp_to_top_down"]


@dataclass(frozen=True)
class WarpSettings:
    """How real pixels are gathered into top-down pixels."""

    surface_tolerance_m: float = field(default=0.01, metadata=positive("m"))
    """Samples of one top-down pixel within this distance of its nearest one (along the
    top-down camera's axis) make its surface, metres; farther ones are hidden under it."""
    fill_radius_px: int = field(default=3, metadata=at_least(0, "px"))
    """Holes at most this many top-down pixels from a reached pixel are filled from their
    neighbours; farther ones are bare table."""
    min_height_m: float = -0.03
    """Points lower than this above the table are dropped (the floor past the table's edge,
    depth noise), metres."""
    supersample: int = field(default=4, metadata=at_least(1))
    """Sub-cells per top-down pixel along each axis: the z-buffer works on sub-cells, and a
    pixel is the mean of its reached sub-cells, so a surface the real camera sees obliquely
    (many samples on a small area, the side of a fold) weighs by its area, not its samples."""
    centre_sigma_px: float = field(default=0.3, metadata=positive("px"))
    """A pixel's sub-cells weigh by a Gaussian of this width around the pixel centre, pixels:
    the top-down camera samples each pixel at its centre (a mask edge or a fold edge falls
    where its centre ray says), the neighbouring sub-cells steady the estimate."""
    max_height_m: float = field(default=1.0, metadata=positive("m"))
    """Points higher than this above the table are dropped (arms, people), metres."""

    def __post_init__(self) -> None:
        validate(self)


@dataclass(frozen=True, eq=False)
class TopDownView:
    """The real images seen from the policy's top-down camera."""

    camera: CameraModel
    """The top-down camera."""
    rgb: np.ndarray
    """(H, W, 3) uint8 colour."""
    depth: np.ndarray
    """(H, W) float32 distance along the top-down camera's axis, metres."""
    mask: np.ndarray
    """(H, W) bool garment mask."""
    seen: np.ndarray
    """(H, W) bool: pixels some real pixel reached."""
    filled: np.ndarray
    """(H, W) bool: holes filled from their neighbours (the remaining holes are bare table)."""
    samples: int
    """Real pixels that reached the top-down image."""

    @property
    def unseen(self) -> np.ndarray:
        """(H, W) bool: holes made bare table (neither reached nor filled)."""
        return ~self.seen & ~self.filled


def table_depth_m(camera: CameraModel) -> np.ndarray:
    """(H, W) float32 depth along ``camera``'s axis of the table plane z = 0, metres."""
    rows, cols = np.meshgrid(np.arange(camera.height), np.arange(camera.width), indexing="ij")
    table = pixel_to_world(camera, np.stack([rows, cols], -1).astype(np.float64))
    return _camera_z(camera, table).astype(np.float32)


def _camera_z(camera: CameraModel, points_world: np.ndarray) -> np.ndarray:
    camera_from_world = np.linalg.inv(camera.world_from_camera)
    return points_world @ camera_from_world[2, :3] + camera_from_world[2, 3]


def warp_to_top_down(rgb: np.ndarray, depth_m: np.ndarray, mask: np.ndarray, source: CameraModel,
                     target: CameraModel, *, settings: WarpSettings | None = None) -> TopDownView:
    """Forward-project the real images into the top-down camera (see the module docstring).

    Args:
        rgb: (h, w, 3) uint8 colour of the real camera.
        depth_m: (h, w) depth along the real camera's axis, metres (0: no measurement).
        mask: (h, w) bool garment mask of the real camera.
        source: The real camera (pose in the robot's world frame).
        target: The top-down camera of the policy.
        settings: Z-buffer tolerance, hole filling and height limits.

    """
    settings = settings or WarpSettings()
    depth = np.asarray(depth_m, np.float64)
    valid = np.isfinite(depth) & (depth > 0)
    rows, cols = np.nonzero(valid)
    pixels = np.stack([rows, cols], -1).astype(np.float64)
    world = pixel_to_world(source, pixels, depth_m=depth[rows, cols])
    keep = (world[:, 2] >= settings.min_height_m) & (world[:, 2] <= settings.max_height_m)
    rows, cols, world = rows[keep], cols[keep], world[keep]
    z = _camera_z(target, world)
    fine = settings.supersample
    sub = np.floor((world_to_pixel(target, world) + 0.5) * fine).astype(np.int64)
    sub_height, sub_width = target.height * fine, target.width * fine
    inside = ((sub[:, 0] >= 0) & (sub[:, 0] < sub_height) & (sub[:, 1] >= 0)
              & (sub[:, 1] < sub_width) & (z > 0))
    rows, cols, sub, z = rows[inside], cols[inside], sub[inside], z[inside]
    cell = sub[:, 0] * sub_width + sub[:, 1]
    cells = sub_height * sub_width
    nearest = np.full(cells, np.inf)
    np.minimum.at(nearest, cell, z)
    top = z <= nearest[cell] + settings.surface_tolerance_m
    cell, z = cell[top], z[top]
    samples = np.concatenate([np.asarray(rgb, np.float64)[rows[top], cols[top]], z[:, None],
                              np.asarray(mask, bool)[rows[top], cols[top]][:, None]], axis=1)
    # each sub-cell's top surface (the mean of its samples), then each pixel's mean over its
    # reached sub-cells: an area average, however densely the real camera sampled each part
    per_cell = np.bincount(cell, minlength=cells).astype(np.float64)
    occupied = np.flatnonzero(per_cell)
    means = np.stack([np.bincount(cell, weights=samples[:, c], minlength=cells)[occupied]
                      for c in range(5)], axis=1) / per_cell[occupied, None]
    sub_row, sub_col = occupied // sub_width, occupied % sub_width
    pixel = (sub_row // fine) * target.width + sub_col // fine
    offset_row = (sub_row % fine + 0.5) / fine - 0.5  # sub-cell centre from the pixel centre, px
    offset_col = (sub_col % fine + 0.5) / fine - 0.5
    weight = np.exp(-(offset_row**2 + offset_col**2) / (2.0 * settings.centre_sigma_px**2))
    size = target.height * target.width
    total = np.bincount(pixel, weights=weight, minlength=size)
    with np.errstate(invalid="ignore", divide="ignore"):
        columns = [np.bincount(pixel, weights=weight * means[:, c], minlength=size) / total
                   for c in range(5)]
    count = np.bincount(pixel, minlength=size)
    shape = (target.height, target.width)
    values = np.stack(columns, -1).reshape(*shape, 5)
    seen = (count > 0).reshape(shape)
    values, filled = _fill_holes(values, seen, settings.fill_radius_px)
    known = seen | filled
    table = table_depth_m(target)
    background = values[seen & (values[..., 4] < 0.5)][:, :3]
    table_rgb = np.median(background, axis=0) if len(background) else np.zeros(3)
    out_rgb = np.where(known[..., None], values[..., :3], table_rgb)
    out_depth = np.where(known, values[..., 3], table)
    return TopDownView(
        camera=target,
        rgb=np.clip(np.rint(out_rgb), 0, 255).astype(np.uint8),
        depth=out_depth.astype(np.float32),
        mask=known & (values[..., 4] >= 0.5),
        seen=seen,
        filled=filled,
        samples=len(cell),
    )


def _fill_holes(values: np.ndarray, seen: np.ndarray, radius_px: int) -> tuple[np.ndarray, np.ndarray]:
    """Grow the reached pixels into the holes, one ring of 8-neighbours per step.

    Each hole pixel next to known ones takes the mean of their values (channels of ``values``),
    for ``radius_px`` steps. Returns the values and the (H, W) bool map of filled pixels.
    """
    values = np.where(seen[..., None], values, 0.0)
    known = seen.copy()
    for _ in range(radius_px):
        holes = ~known
        if not holes.any():
            break
        total = _neighbour_sum(values * known[..., None])
        count = _neighbour_sum(known.astype(np.float64)[..., None])[..., 0]
        grow = holes & (count > 0)
        if not grow.any():
            break
        values[grow] = total[grow] / count[grow][:, None]
        known = known | grow
    return values, known & ~seen


def _neighbour_sum(image: np.ndarray) -> np.ndarray:
    """(H, W, C) sum over each pixel's 8 neighbours (zero outside the image)."""
    padded = np.pad(image, ((1, 1), (1, 1), (0, 0)))
    height, width = image.shape[:2]
    total = np.zeros_like(image)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr or dc:
                total += padded[1 + dr:1 + dr + height, 1 + dc:1 + dc + width]
    return total
