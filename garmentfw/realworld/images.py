"""The real camera's colour, depth and mask images: read from files, checked, undistorted.

- colour: an 8-bit RGB (or RGBA, alpha ignored) image file OpenCV reads (PNG, JPEG);
- depth: z-depth aligned to the colour image, a 16-bit PNG (or ``.npy`` of integers) in units
  of ``depth_unit_m`` (default millimetres), or a float32 TIFF / ``.npy`` in metres (or
  ``depth_unit_m``); 0 or non-finite: no measurement;
- mask: the garment segmentation, any 8- or 16-bit image file; non-zero pixels are garment.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from garmentfw.camera import pixel_to_world
from garmentfw.errors import ConfigError
from garmentfw.realworld.camerafile import RealCamera

__all__ = ["GARMENT_HEIGHT_M", "TABLE_BAND_M", "TABLE_SHARE", "RealImages", "check_table_plane",
           "depth_to_m", "read_images", "undistort"]

TABLE_BAND_M = 0.03
"""A background point within this height of z = 0 counts as lying on the table, metres."""
TABLE_SHARE = 0.2
"""At least this share of the background points must lie on the table (a wrong pose or depth
unit puts almost none there)."""
GARMENT_HEIGHT_M = (-0.05, 0.5)
"""The median height of the garment's points must lie in this range, metres."""


@dataclass(frozen=True, eq=False)
class RealImages:
    """What the real camera took, in its own pixels (after undistortion when it has any)."""

    rgb: np.ndarray
    """(H, W, 3) uint8 colour."""
    depth_m: np.ndarray
    """(H, W) float32 distance along the optical axis, metres; 0 where nothing was measured."""
    mask: np.ndarray
    """(H, W) bool garment segmentation."""


def read_images(rgb_path: Path | str, depth_path: Path | str, mask_path: Path | str,
                camera: RealCamera) -> RealImages:
    """Read, check and undistort the three images of one decision.

    Raises:
        ConfigError: In one line: a file is missing or unreadable, of the wrong kind or size
            (every image must be ``camera.model.width`` x ``height``), the mask is empty, or no
            garment pixel has a depth, or the calibration does not put the table at z = 0
            (:func:`check_table_plane`).

    """
    import cv2

    size = (camera.model.height, camera.model.width)
    colour = _read(Path(rgb_path), "--rgb")
    if colour.dtype != np.uint8 or colour.ndim != 3 or colour.shape[2] not in (3, 4):
        raise ConfigError(f"--rgb {rgb_path}: expected an 8-bit colour image, got "
                          f"{colour.dtype} of shape {colour.shape}; save the colour frame as 8-bit RGB PNG")
    rgb = np.ascontiguousarray(cv2.cvtColor(colour[..., :3], cv2.COLOR_BGR2RGB))
    depth = depth_to_m(_read(Path(depth_path), "--depth"), camera, where=f"--depth {depth_path}")
    raw_mask = _read(Path(mask_path), "--mask")
    if raw_mask.ndim == 3:
        raw_mask = raw_mask[..., :3].max(axis=2)
    mask = np.asarray(raw_mask) != 0
    for flag, path, image in (("--rgb", rgb_path, rgb), ("--depth", depth_path, depth),
                              ("--mask", mask_path, mask)):
        if image.shape[:2] != size:
            raise ConfigError(f"{flag} {path} is {image.shape[1]} x {image.shape[0]} pixels but the "
                              f"camera file says {size[1]} x {size[0]}; give the images the "
                              "calibration was made for (depth aligned to colour)")
    if not mask.any():
        raise ConfigError(f"--mask {mask_path} is empty: no garment pixel; segment the garment "
                          "(non-zero = garment) or check that it lies in the camera's view")
    if not (depth[mask] > 0).any():
        raise ConfigError(f"--depth {depth_path} has no measurement under the garment mask; check "
                          "that depth is aligned to the colour image and depth_unit_m is right")
    images = RealImages(rgb=rgb, depth_m=depth, mask=mask)
    images = undistort(images, camera) if camera.distorted else images
    check_table_plane(images, camera)
    return images


def check_table_plane(images: RealImages, camera: RealCamera) -> None:
    """Check that the calibration puts the table at z = 0 and the garment on it.

    The real pixels with a depth are back-projected through ``world_from_camera``; a pose given
    the wrong way round (camera-from-world), in millimetres, or a wrong ``depth_unit_m`` puts
    the table elsewhere.

    Raises:
        ConfigError: The garment's median height is outside :data:`GARMENT_HEIGHT_M`, or fewer
            than :data:`TABLE_SHARE` of at least 1000 background points lie within
            :data:`TABLE_BAND_M` of z = 0.

    """
    depth = images.depth_m
    rows, cols = np.nonzero(depth > 0)
    world = pixel_to_world(camera.model, np.stack([rows, cols], 1).astype(np.float64),
                           depth_m=depth[rows, cols])
    garment = images.mask[rows, cols]
    height = float(np.median(world[garment, 2]))
    background = world[~garment, 2]
    share = float((np.abs(background) <= TABLE_BAND_M).mean()) if len(background) else 1.0
    low, high = GARMENT_HEIGHT_M
    if not low <= height <= high or (len(background) >= 1000 and share < TABLE_SHARE):
        raise ConfigError(f"the camera file does not put the table at z = 0: the garment lies at "
                          f"z = {height:.3f} m and {100 * share:.0f} % of the other pixels are within "
                          f"{100 * TABLE_BAND_M:.0f} cm of the table; check world_from_camera "
                          "(camera-to-world, not its inverse; metres) and depth_unit_m")


def depth_to_m(raw: np.ndarray, camera: RealCamera, *, where: str = "depth") -> np.ndarray:
    """(H, W) float32 depth in metres of a stored depth image (0 where nothing was measured).

    Raises:
        ConfigError: The image is not one channel, 8-bit (too coarse for depth), or neither an
            integer nor a float image.

    """
    raw = np.asarray(raw)
    if raw.ndim != 2:
        raise ConfigError(f"{where}: depth must have one channel, got shape {raw.shape}; save the "
                          "z-depth as a 16-bit PNG in millimetres or a float32 TIFF in metres")
    if raw.dtype in (np.uint8, np.int8, np.bool_):
        raise ConfigError(f"{where}: an 8-bit depth image is too coarse; save it as a 16-bit PNG "
                          "in millimetres or a float32 TIFF in metres")
    if not (np.issubdtype(raw.dtype, np.integer) or np.issubdtype(raw.dtype, np.floating)):
        raise ConfigError(f"{where}: depth of type {raw.dtype} is neither integer nor float")
    depth = raw.astype(np.float64) * camera.depth_scale_m(raw.dtype)
    depth[~np.isfinite(depth) | (depth < 0)] = 0.0
    return depth.astype(np.float32)


def undistort(images: RealImages, camera: RealCamera) -> RealImages:
    """The images as a distortion-free camera with the same intrinsics would take them.

    Colour is interpolated bilinearly; depth and mask take the nearest pixel (no depth is made
    up between a garment edge and the table behind it).
    """
    import cv2

    model = camera.model
    k = np.asarray(model.intrinsics, np.float64)
    map_x, map_y = cv2.initUndistortRectifyMap(k, np.asarray(camera.distortion, np.float64), None,
                                               k, (model.width, model.height), cv2.CV_32FC1)
    rgb = cv2.remap(images.rgb, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    depth = cv2.remap(images.depth_m, map_x, map_y, cv2.INTER_NEAREST,
                      borderMode=cv2.BORDER_CONSTANT, borderValue=0.0)
    mask = cv2.remap(images.mask.astype(np.uint8), map_x, map_y, cv2.INTER_NEAREST,
                     borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    return RealImages(rgb=rgb, depth_m=depth, mask=mask.astype(bool))


def _read(path: Path, flag: str) -> np.ndarray:
    """The image (or ``.npy`` array) at ``path``, as stored (OpenCV's BGR channel order)."""
    if not path.is_file():
        raise ConfigError(f"{flag} {path} not found; give an existing image file")
    if path.suffix.lower() == ".npy":
        try:
            return np.load(path, allow_pickle=False)
        except (OSError, ValueError) as error:
            raise ConfigError(f"{flag} {path} is not a readable .npy array ({error})") from None
    import cv2

    image = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if image is None:
        raise ConfigError(f"{flag} {path} is not an image OpenCV can read; save it as PNG "
                          "(depth: 16-bit PNG or float32 TIFF)")
    return np.asarray(image)
