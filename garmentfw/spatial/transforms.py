"""Rotation x scale transform sets and their exact inverse maps.

A transform ``k`` of a set has a rotation ``theta_k`` (radians) and a scale ``s_k``. The
transformed image has the size of the observation and shows it rotated by ``-theta_k`` about the
image centre and magnified by ``s_k``, so that a world direction at angle ``theta_k`` (from +x
towards +y, seen from above) runs along the transformed image's columns. Action geometry is
therefore fixed in transformed pixels: a fling's grasps lie on one row, a pick-and-place moves
along +col.

Coordinates: pixels are (row, col), pixel centres at integers. With the image centre
``(cr, cc) = ((H - 1) / 2, (W - 1) / 2)`` let ``u = col - cc`` and ``v = cr - row`` (for the
top-down camera ``u`` grows with world x and ``v`` with world y). Then

    [u', v'] = s R(-theta) [u, v]         (original -> transformed)
    [u,  v ] = R(theta) [u', v'] / s      (transformed -> original, exact)

Both directions are closed-form, so the image warps (:mod:`garmentfw.spatial.warp`) sample the
original exactly at ``to_original`` and any transformed pixel maps back without error.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from garmentfw.camera import pixel_to_world
from garmentfw.types import CameraModel

__all__ = [
    "STANDARD",
    "SpatialTransform",
    "TransformSet",
    "known_set",
    "known_sets",
    "transform_set",
]


@dataclass(frozen=True)
class SpatialTransform:
    """One rotation and scale of a transform set."""

    rotation_rad: float
    """World angle of the transformed image's column axis, radians."""
    scale: float
    """Magnification (> 1 zooms in: fixed pixel widths span less of the world)."""


@dataclass(frozen=True)
class TransformSet:
    """Rotations x scales applied to one observation, with the action geometry they share.

    Index ``k = i_rotation * len(scales) + i_scale`` (rotation-major).
    """

    rotations_rad: tuple[float, ...]
    """Rotation angles, radians."""
    scales: tuple[float, ...]
    """Scales (dimensionless)."""
    image_size: tuple[int, int] = (128, 128)
    """(height, width) of the observation and of every transformed image, pixels."""
    fling_half_width_px: float = 16.0
    """Half the distance between the two fling grasps in a transformed image, pixels."""
    place_distance_px: float = 10.0
    """Pick-to-place distance of a pick-and-place in a transformed image, pixels."""
    fling_max_abs_rotation_rad: float = math.pi / 2
    """Flings use only rotations with ``|theta| <=`` this, so the left grasp stays left, radians."""
    name: str = "custom"
    """Preset name, for records."""
    transforms: tuple[SpatialTransform, ...] = field(init=False, repr=False)
    """Every (rotation, scale), index order."""

    def __post_init__(self) -> None:
        if not self.rotations_rad or not self.scales:
            raise ValueError("a transform set needs at least one rotation and one scale")
        if min(self.scales) <= 0:
            raise ValueError(f"scales must be positive, got {self.scales}")
        items = tuple(
            SpatialTransform(float(r), float(s)) for r in self.rotations_rad for s in self.scales
        )
        object.__setattr__(self, "transforms", items)

    def __len__(self) -> int:
        return len(self.transforms)

    @property
    def rotations(self) -> np.ndarray:
        """(K,) rotation of every transform, radians."""
        return np.array([t.rotation_rad for t in self.transforms])

    @property
    def scale_values(self) -> np.ndarray:
        """(K,) scale of every transform."""
        return np.array([t.scale for t in self.transforms])

    @property
    def fling_allowed(self) -> np.ndarray:
        """(K,) bool: transforms whose rotation a fling may use (``|theta| <= 90 deg``)."""
        return np.abs(self.rotations) <= self.fling_max_abs_rotation_rad + 1e-9

    def index(self, rotation_index: int, scale_index: int) -> int:
        """Transform index of a (rotation, scale) pair of indices."""
        return rotation_index * len(self.scales) + scale_index

    def _centre(self) -> tuple[float, float]:
        height, width = self.image_size
        return (height - 1) / 2.0, (width - 1) / 2.0

    def to_original(self, k: np.ndarray | int, pixels: np.ndarray) -> np.ndarray:
        """Map transformed-image pixels of transform(s) ``k`` to original-image pixels.

        Args:
            k: Transform index, scalar or an array broadcastable against ``pixels[..., 0]``.
            pixels: (..., 2) float pixels (row, col) of the transformed image.

        Returns:
            (..., 2) float pixels (row, col) of the observation image (exact, no rounding).

        """
        return self._map(k, np.asarray(pixels, dtype=np.float64), inverse=True)

    def to_transformed(self, k: np.ndarray | int, pixels: np.ndarray) -> np.ndarray:
        """Map original-image pixels to transformed-image pixels of transform(s) ``k``."""
        return self._map(k, np.asarray(pixels, dtype=np.float64), inverse=False)

    def to_world(
        self,
        camera: CameraModel,
        k: np.ndarray | int,
        pixels: np.ndarray,
        *,
        depth_m: np.ndarray | float | None = None,
        plane_z_m: float = 0.0,
    ) -> np.ndarray:
        """Transformed-image pixels -> original pixels -> (..., 3) world points, metres.

        Uses :func:`garmentfw.camera.pixel_to_world`; with ``depth_m`` None the ray meets the
        plane ``z = plane_z_m``.
        """
        original = self.to_original(k, pixels)
        return pixel_to_world(camera, original, depth_m=depth_m, plane_z_m=plane_z_m)

    def _map(self, k: np.ndarray | int, px: np.ndarray, *, inverse: bool) -> np.ndarray:
        k_arr = np.asarray(k)
        if k_arr.size and (k_arr.min() < 0 or k_arr.max() >= len(self)):
            raise IndexError(
                f"transform index {k_arr.min()}..{k_arr.max()} outside 0..{len(self) - 1}"
            )
        theta = self.rotations[k_arr]
        scale = self.scale_values[k_arr]
        cr, cc = self._centre()
        u, v = px[..., 1] - cc, cr - px[..., 0]
        cos, sin = np.cos(theta), np.sin(theta)
        if inverse:  # [u, v] = R(theta) [u', v'] / s
            u2, v2 = (cos * u - sin * v) / scale, (sin * u + cos * v) / scale
        else:  # [u', v'] = s R(-theta) [u, v]
            u2, v2 = scale * (cos * u + sin * v), scale * (-sin * u + cos * v)
        return np.stack([cr - v2, u2 + cc], axis=-1)

    def sampling_grid(self) -> np.ndarray:
        """(K, H, W, 2) float original pixel (row, col) that each transformed pixel samples."""
        height, width = self.image_size
        rows, cols = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
        grid = np.stack([rows, cols], axis=-1).astype(np.float64)
        k = np.arange(len(self))[:, None, None]
        return self.to_original(k, grid[None])


STANDARD = TransformSet(
    rotations_rad=tuple(math.radians(-180.0 + 22.5 * i) for i in range(16)),
    scales=(0.75, 1.0, 1.5, 2.0, 2.5),
    name="standard",
)
"""The core's transform set: 16 rotations over 360 deg (22.5 deg apart) x scales
{0.75, 1, 1.5, 2, 2.5}, a 16-pixel fling half-width and a 10-pixel pick-and-place distance."""


def known_sets() -> dict[str, TransformSet]:
    """Every named transform set by name: :data:`STANDARD` and the plugins' ones.

    Plugins register theirs with the ``garmentfw_transform_sets`` hook.
    """
    from garmentfw.hooks import plugin_manager

    found = {STANDARD.name: STANDARD}
    for registered in plugin_manager().hook.garmentfw_transform_sets():
        found.update(registered or {})
    return found


def known_set(name: str, key: str = "") -> TransformSet:
    """The transform set ``name`` of :func:`known_sets`.

    Raises:
        ConfigError: No set has that name (the message names the config field ``key``, if given).

    """
    found = known_sets()
    if name not in found:
        from garmentfw.errors import ConfigError

        field_name = f"{key} = {name!r}: " if key else ""
        raise ConfigError(f"{field_name}unknown transform set '{name}'; known: {', '.join(sorted(found))} "
                          "(install the plugin that provides it; `garmentfw plugins` lists them)")
    return found[name]


def transform_set(
    name: str = STANDARD.name,
    *,
    image_size: tuple[int, int] | None = None,
    rotations_deg: Sequence[float] | None = None,
    scales: Sequence[float] | None = None,
    fling_half_width_px: float | None = None,
    place_distance_px: float | None = None,
) -> TransformSet:
    """Build a named preset, optionally with some of its fields replaced.

    Args:
        name: A name of :func:`known_sets` (``standard``, or one a plugin registers).
        image_size: (height, width) of the observation, pixels.
        rotations_deg: Replacement rotations, degrees.
        scales: Replacement scales.
        fling_half_width_px: Replacement fling half-width, transformed pixels.
        place_distance_px: Replacement pick-to-place distance, transformed pixels.

    """
    base = known_set(name)
    return TransformSet(
        rotations_rad=base.rotations_rad
        if rotations_deg is None
        else tuple(math.radians(r) for r in rotations_deg),
        scales=base.scales if scales is None else tuple(float(s) for s in scales),
        image_size=base.image_size if image_size is None else tuple(image_size),  # type: ignore[arg-type]
        fling_half_width_px=base.fling_half_width_px
        if fling_half_width_px is None
        else fling_half_width_px,
        place_distance_px=base.place_distance_px
        if place_distance_px is None
        else place_distance_px,
        fling_max_abs_rotation_rad=base.fling_max_abs_rotation_rad,
        name=name,
    )
