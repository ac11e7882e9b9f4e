"""Apply a transform set to images in one batch: NumPy/OpenCV on the CPU, or torch on CPU/GPU.

Every backend samples the original image exactly at :meth:`TransformSet.sampling_grid`, so a
transformed pixel ``(k, row, col)`` shows the original at ``to_original(k, (row, col))``.
torch is imported inside the functions that need it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np

from garmentfw.spatial.transforms import TransformSet
from garmentfw.types import Observation

if TYPE_CHECKING:
    import torch

__all__ = [
    "TransformedObservation",
    "lookup_nearest",
    "transform_images",
    "transform_images_torch",
    "transform_observation",
]


@dataclass(frozen=True, eq=False)
class TransformedObservation:
    """An observation under every transform of a set (NumPy arrays or torch tensors)."""

    rgb: Any
    """(K, H, W, 3) uint8 (NumPy) or (K, 3, H, W) float in [0, 1] (torch)."""
    depth: Any
    """(K, H, W) float32 depth, metres; outside the original image: ``depth_fill``."""
    mask: Any
    """(K, H, W) bool garment mask (nearest sampling)."""


def lookup_nearest(image: np.ndarray, pixels: np.ndarray, *, fill: Any = 0) -> np.ndarray:
    """Nearest-pixel values of ``image`` at float ``pixels`` (..., 2) (row, col).

    Pixels are rounded half up (``floor(x + 0.5)``); those outside the image get ``fill``.
    """
    image = np.asarray(image)
    height, width = image.shape[:2]
    index = np.floor(np.asarray(pixels) + 0.5).astype(np.int64)
    rows, cols = index[..., 0], index[..., 1]
    inside = (rows >= 0) & (rows < height) & (cols >= 0) & (cols < width)
    values = image[np.clip(rows, 0, height - 1), np.clip(cols, 0, width - 1)]
    fill_arr = np.asarray(fill, dtype=image.dtype)
    inside_b = inside.reshape(inside.shape + (1,) * (values.ndim - inside.ndim))
    return np.where(inside_b, values, fill_arr)


def transform_images(
    transforms: TransformSet,
    image: np.ndarray,
    *,
    interpolation: str = "linear",
    fill: float = 0.0,
) -> np.ndarray:
    """Warp one (H, W) or (H, W, C) image by every transform: (K, H, W[, C]) NumPy array.

    Args:
        transforms: The transform set (its ``image_size`` must match the image).
        image: The observation image.
        interpolation: ``linear`` (OpenCV bilinear) or ``nearest`` (:func:`lookup_nearest`).
        fill: Value outside the original image.

    """
    image = np.asarray(image)
    if tuple(image.shape[:2]) != tuple(transforms.image_size):
        raise ValueError(
            f"image {image.shape[:2]} does not match the transform set {transforms.image_size}"
        )
    grid = transforms.sampling_grid()
    if interpolation == "nearest":
        return lookup_nearest(image, grid, fill=fill)
    if interpolation != "linear":
        raise ValueError(f"interpolation must be 'linear' or 'nearest', got {interpolation!r}")
    source = image.astype(np.float32) if image.dtype == np.bool_ else image
    out = [
        cv2.remap(
            source,
            grid[k, ..., 1].astype(np.float32),
            grid[k, ..., 0].astype(np.float32),
            interpolation=cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_CONSTANT,
            borderValue=fill,
        )
        for k in range(len(transforms))
    ]
    return np.stack(out).astype(image.dtype, copy=False)


def transform_images_torch(
    transforms: TransformSet,
    images: torch.Tensor | np.ndarray,
    *,
    mode: str = "bilinear",
    fill: float = 0.0,
    device: str | None = None,
) -> torch.Tensor:
    """Warp a (C, H, W) image by every transform in one ``grid_sample`` call: (K, C, H, W).

    Args:
        transforms: The transform set.
        images: (C, H, W) tensor or array; floats are kept, integers converted to float32.
        mode: ``bilinear`` or ``nearest``.
        fill: Value outside the original image.
        device: Torch device (``cpu``, ``cuda``); default: the tensor's own.

    """
    import torch
    import torch.nn.functional as F

    tensor = torch.as_tensor(images)
    if device is not None:
        tensor = tensor.to(device)
    if not tensor.is_floating_point():
        tensor = tensor.float()
    channels, height, width = tensor.shape
    if (height, width) != tuple(transforms.image_size):
        raise ValueError(
            f"image {(height, width)} does not match the transform set {transforms.image_size}"
        )
    if mode == "nearest":  # the same rounding as lookup_nearest, so masks agree exactly
        index = np.floor(transforms.sampling_grid() + 0.5).astype(np.int64)
        inside = (index[..., 0] >= 0) & (index[..., 0] < height)
        inside &= (index[..., 1] >= 0) & (index[..., 1] < width)
        flat = np.clip(index[..., 0], 0, height - 1) * width + np.clip(index[..., 1], 0, width - 1)
        flat_t = torch.as_tensor(flat.reshape(-1), device=tensor.device)
        values = tensor.reshape(channels, -1)[:, flat_t]
        values = values.reshape(channels, len(transforms), height, width).permute(1, 0, 2, 3)
        inside_t = torch.as_tensor(inside, device=tensor.device)[:, None]
        return torch.where(inside_t, values, torch.full_like(values, fill))
    if mode != "bilinear":
        raise ValueError(f"mode must be 'bilinear' or 'nearest', got {mode!r}")
    norm = _normalised_grid(transforms, tensor.dtype, tensor.device)
    batch = tensor.unsqueeze(0).expand(len(transforms), channels, height, width)
    if fill == 0.0:
        return F.grid_sample(batch, norm, mode=mode, padding_mode="zeros", align_corners=True)
    # Sample (value - fill) with zero padding, then add fill back: a constant border.
    out = F.grid_sample(batch - fill, norm, mode=mode, padding_mode="zeros", align_corners=True)
    return out + fill


_GRIDS: dict[tuple[int, Any, Any], tuple[TransformSet, Any]] = {}


def _normalised_grid(transforms: TransformSet, dtype: Any, device: Any) -> Any:
    """(K, H, W, 2) ``grid_sample`` grid of the set, made once per set, dtype and device."""
    import torch

    key = (id(transforms), dtype, device)
    cached = _GRIDS.get(key)
    if cached is not None and cached[0] is transforms:
        return cached[1]
    height, width = transforms.image_size
    grid = torch.as_tensor(transforms.sampling_grid(), dtype=dtype, device=device)
    # align_corners=True: -1 and +1 are the centres of the first and last pixels.
    norm = torch.stack(
        [2 * grid[..., 1] / (width - 1) - 1, 2 * grid[..., 0] / (height - 1) - 1], -1
    )
    if len(_GRIDS) >= 16:  # a few sets at a time; the oldest goes
        _GRIDS.pop(next(iter(_GRIDS)))
    _GRIDS[key] = (transforms, norm)  # the set is kept, so its id is not reused meanwhile
    return norm


def transform_observation(
    transforms: TransformSet,
    observation: Observation,
    *,
    backend: str = "numpy",
    device: str = "cpu",
    depth_fill: float | None = None,
) -> TransformedObservation:
    """RGB, depth and mask of an observation under every transform.

    Args:
        transforms: The transform set.
        observation: The observation.
        backend: ``numpy`` (OpenCV) or ``torch``.
        device: Torch device for the ``torch`` backend.
        depth_fill: Depth outside the original image, metres; default the image's largest depth
            (the table, seen from a top-down camera).

    """
    fill = float(np.max(observation.depth)) if depth_fill is None else depth_fill
    if backend == "numpy":
        return TransformedObservation(
            rgb=transform_images(transforms, observation.rgb),
            depth=transform_images(transforms, observation.depth.astype(np.float32), fill=fill),
            mask=transform_images(
                transforms, observation.mask, interpolation="nearest", fill=False
            ),
        )
    if backend != "torch":
        raise ValueError(f"backend must be 'numpy' or 'torch', got {backend!r}")
    import torch

    rgb = torch.as_tensor(observation.rgb).permute(2, 0, 1).float() / 255.0
    depth = torch.as_tensor(observation.depth.astype(np.float32))[None]
    mask = torch.as_tensor(observation.mask.astype(np.float32))[None]
    return TransformedObservation(
        rgb=transform_images_torch(transforms, rgb, device=device),
        depth=transform_images_torch(transforms, depth, fill=fill, device=device)[:, 0],
        mask=transform_images_torch(transforms, mask, mode="nearest", device=device)[:, 0] > 0.5,
    )
