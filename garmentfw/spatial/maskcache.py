"""Caches behind the fast spatial action masks (:func:`garmentfw.spatial.masks.action_masks`).

Two bounded least-recently-used caches, both process-wide:

- ``SOURCE_CACHE``, per transform set: the integer observation pixel that every transformed
  pixel's pick, left and right grasp samples (:class:`SourceIndices`), so that the garment part
  of the masks, the only part that changes between steps, is three array lookups;
- ``REACH_CACHE``, per transform set, camera, arms and reach maps: the reach part of the masks
  (:class:`ReachMasks`), fixed for a fixed camera and arms.

Keys hold the exact bytes of every input that the masks depend on (a digest for the reach maps),
so a changed camera, arm or reach map is a miss, never a stale hit. :func:`mask_cache_info`
reports hits and misses; :func:`clear_mask_caches` frees the memory.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from garmentfw.spatial.transforms import TransformSet
from garmentfw.types import ArmBase, CameraModel

__all__ = [
    "BLOCK_TRANSFORMS",
    "REACH_CACHE",
    "SOURCE_CACHE",
    "CacheInfo",
    "LruCache",
    "ReachMasks",
    "SourceIndices",
    "clear_mask_caches",
    "flat_index",
    "lookup_flat",
    "mask_cache_info",
    "reach_key",
    "source_indices",
    "transform_key",
]

BLOCK_TRANSFORMS = 8
"""Transforms per block of the cache-miss computations: the temporaries of 8 images of 128 x 128
fit the CPU caches, which halves the time of these per-pixel operations."""


@dataclass(frozen=True)
class CacheInfo:
    """Counters of one cache."""

    hits: int
    """Lookups that found their entry."""
    misses: int
    """Lookups that did not."""
    size: int
    """Entries held now."""
    maxsize: int
    """Entries held at most; the least recently used goes first."""


class LruCache[V]:
    """A thread-safe mapping of at most ``maxsize`` entries that drops the least recently used."""

    def __init__(self, maxsize: int) -> None:
        if maxsize < 1:
            raise ValueError(f"maxsize must be at least 1, got {maxsize}")
        self.maxsize = maxsize
        self._entries: OrderedDict[Hashable, V] = OrderedDict()
        self._lock = threading.Lock()
        self._hits = self._misses = 0

    def get(self, key: Hashable) -> V | None:
        """The entry of ``key`` (now the most recently used), or None; counts a hit or a miss."""
        with self._lock:
            value = self._entries.get(key)
            if value is None:
                self._misses += 1
                return None
            self._entries.move_to_end(key)
            self._hits += 1
            return value

    def put(self, key: Hashable, value: V) -> None:
        """Store an entry, dropping the least recently used ones beyond ``maxsize``."""
        with self._lock:
            self._entries[key] = value
            self._entries.move_to_end(key)
            while len(self._entries) > self.maxsize:
                self._entries.popitem(last=False)

    def info(self) -> CacheInfo:
        """Hits, misses and size so far."""
        with self._lock:
            return CacheInfo(self._hits, self._misses, len(self._entries), self.maxsize)

    def clear(self) -> None:
        """Drop every entry and reset the counters."""
        with self._lock:
            self._entries.clear()
            self._hits = self._misses = 0


@dataclass(frozen=True, eq=False)
class SourceIndices:
    """Flat index ``row * W + col`` of the observation pixel nearest to each action point.

    Arrays are (K, H, W) ``intp`` over the transformed pixels; a point outside the observation
    gets ``H * W``, the index of the ``False`` that :func:`lookup_flat` appends.
    """

    pick: np.ndarray
    """Pick-and-place pick, which is also the fling's centre."""
    left: np.ndarray
    """Fling ``-w`` grasp."""
    right: np.ndarray
    """Fling ``+w`` grasp."""


@dataclass(frozen=True, eq=False)
class ReachMasks:
    """The reach part of one transform set's masks for one camera, arm set and reach maps.

    Arrays are (K, H, W) bool and read-only (shared by every call that hits the cache).
    """

    pick_place_arms: Mapping[str, np.ndarray]
    """Arm name -> that arm reaches both pick and place."""
    workspace_pick_place: np.ndarray
    """Union of :attr:`pick_place_arms`."""
    fling_ordered: np.ndarray
    """The first arm reaches the ``-w`` grasp and the second the ``+w`` grasp."""
    fling_swapped: np.ndarray
    """The second arm reaches the ``-w`` grasp and the first the ``+w`` grasp."""
    fling_allowed: Mapping[str, np.ndarray]
    """Fling assignment mode (``both``, ``ordered``) -> workspace AND allowed rotation."""


SOURCE_CACHE: LruCache[SourceIndices] = LruCache(2)
"""Transform set -> :class:`SourceIndices` (about 31 MB per 80 transforms of 128 x 128)."""
REACH_CACHE: LruCache[ReachMasks] = LruCache(4)
"""Transform set, camera, arms, reach maps -> :class:`ReachMasks` (about 9 MB each for two arms
at that size)."""


def mask_cache_info() -> dict[str, CacheInfo]:
    """Counters of the two caches, ``source`` and ``reach``."""
    return {"source": SOURCE_CACHE.info(), "reach": REACH_CACHE.info()}


def clear_mask_caches() -> None:
    """Empty both caches (the next masks recompute everything)."""
    SOURCE_CACHE.clear()
    REACH_CACHE.clear()


def _float_bytes(*values: float) -> bytes:
    """Exact bytes of float64 values (``-0.0`` and ``0.0`` differ)."""
    return np.asarray(values, dtype=np.float64).tobytes()


def transform_key(transforms: TransformSet) -> Hashable:
    """Everything of a transform set that its masks depend on, as exact bytes."""
    angles = [(t.rotation_rad, t.scale) for t in transforms.transforms]
    height, width = transforms.image_size
    return (
        int(height),
        int(width),
        np.asarray(angles, dtype=np.float64).tobytes(),
        _float_bytes(transforms.fling_half_width_px, transforms.place_distance_px,
                     transforms.fling_max_abs_rotation_rad),
    )


def _camera_key(camera: CameraModel) -> Hashable:
    return (
        int(camera.width),
        int(camera.height),
        np.asarray(camera.intrinsics, dtype=np.float64).tobytes(),
        np.asarray(camera.world_from_camera, dtype=np.float64).tobytes(),
    )


def _map_digest(reach: np.ndarray) -> Hashable:
    """Shape and a 128-bit digest of the map as the masks read it (bool)."""
    bits = np.ascontiguousarray(np.asarray(reach, dtype=bool))
    return bits.shape, hashlib.blake2b(bits.tobytes(), digest_size=16).digest()


def reach_key(
    transforms: Hashable,
    camera: CameraModel,
    arms: Sequence[ArmBase],
    reach_maps: Mapping[str, np.ndarray] | None,
) -> Hashable:
    """Key of the reach part: transform set, camera, each arm in order, and its reach map.

    Args:
        transforms: The transform set's :func:`transform_key`.
        camera: The observation camera.
        arms: The arms, in the order the masks receive them.
        reach_maps: Arm name -> reach map; only the maps of ``arms`` are read (the masks
            ignore the others).

    """
    maps = reach_maps or {}
    arm_keys = tuple(
        (arm.name, _float_bytes(*arm.position_m, arm.yaw_rad, arm.reach_m),
         _map_digest(maps[arm.name]) if arm.name in maps else None)
        for arm in arms
    )
    return transforms, _camera_key(camera), arm_keys


def flat_index(pixels: np.ndarray, image_size: tuple[int, int]) -> np.ndarray:
    """(K, ..., 2) float pixels -> flat index of the nearest pixel, ``H * W`` outside the image.

    The rounding and the bounds of :func:`garmentfw.spatial.warp.lookup_nearest`, evaluated on
    blocks of :data:`BLOCK_TRANSFORMS` along the first axis (the same bits, faster).
    """
    blocks = [_flat_index(pixels[start:start + BLOCK_TRANSFORMS], image_size)
              for start in range(0, len(pixels), BLOCK_TRANSFORMS)]
    return np.concatenate(blocks)


def _flat_index(pixels: np.ndarray, image_size: tuple[int, int]) -> np.ndarray:
    height, width = image_size
    index = np.floor(np.asarray(pixels) + 0.5).astype(np.int64)
    rows, cols = index[..., 0], index[..., 1]
    inside = (rows >= 0) & (rows < height) & (cols >= 0) & (cols < width)
    return np.where(inside, rows * width + cols, height * width).astype(np.intp)


def source_indices(points: Mapping[str, np.ndarray], image_size: tuple[int, int]) -> SourceIndices:
    """Read-only :class:`SourceIndices` of the action points of every transformed pixel.

    Args:
        points: Point name -> (K, H, W, 2) float observation pixels; reads ``pick``, ``left``
            and ``right``.
        image_size: (height, width) of the observation, pixels.

    """
    indices = {name: flat_index(points[name], image_size) for name in ("pick", "left", "right")}
    for index in indices.values():
        index.flags.writeable = False  # shared by every call that hits the cache
    return SourceIndices(**indices)


def lookup_flat(image: np.ndarray, index: np.ndarray) -> np.ndarray:
    """Values of an (H, W) bool image at :func:`flat_index` indices; ``False`` outside."""
    table = np.zeros(image.size + 1, dtype=bool)
    table[:-1] = image.ravel()
    return table[index]
