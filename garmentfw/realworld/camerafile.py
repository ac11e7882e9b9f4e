"""``CAMERA.json``: a real RGB-D camera's calibration in the robot's world frame.

The file is one JSON object (docs/realworld.md has an example)::

    {
      "format": "garmentfw.camera/1",
      "width": 640, "height": 480,
      "intrinsics": [[fx, 0, cx], [0, fy, cy], [0, 0, 1]],
      "world_from_camera": [[r11, r12, r13, tx], ..., [0, 0, 0, 1]],
      "distortion": [k1, k2, p1, p2, k3],
      "depth_unit_m": 0.001
    }

- ``width``, ``height``: size of the colour, depth and mask images, pixels.
- ``intrinsics``: the 3x3 pinhole matrix K of the colour image as OpenCV's calibration gives it
  (pixels; the centre of pixel (0, 0) at (0, 0), as in :mod:`garmentfw.camera`).
- ``world_from_camera``: 4x4 rigid transform taking points of the OpenCV camera frame (x right,
  y down, z forward; metres) to the robot's world frame (z up, table top at z = 0, the table
  centre at the origin, metres) -- the hand-eye calibration.
- ``distortion`` (optional): OpenCV distortion coefficients (4, 5, 8, 12 or 14 values); the
  images are undistorted before use. Omitted or all zero: the images are already rectified.
- ``depth_unit_m`` (optional): metres per stored unit of the depth image. Omitted: 0.001 for
  integer images (16-bit PNG in millimetres), 1.0 for float images (metres).
- ``format`` (optional): ``garmentfw.camera/1``; ``comment`` (optional): any text.

The depth image holds the distance along the optical axis (z-depth, what RealSense and Azure
Kinect cameras give when their depth is aligned to the colour image), 0 where nothing was
measured.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.errors import ConfigError
from garmentfw.types import CameraModel

__all__ = ["CAMERA_FORMAT", "RealCamera", "camera_file_dict", "load_camera_file", "parse_camera"]

CAMERA_FORMAT = "garmentfw.camera/1"
"""The ``format`` value of a camera file this version reads."""
_KEYS = ("format", "comment", "width", "height", "intrinsics", "world_from_camera", "distortion",
         "depth_unit_m")
_DISTORTION_SIZES = (4, 5, 8, 12, 14)
_ROTATION_TOLERANCE = 1e-3
"""Largest entry of ``R^T R - I`` accepted for the pose's rotation (a rounded calibration)."""


@dataclass(frozen=True, eq=False)
class RealCamera:
    """A calibrated real RGB-D camera: pinhole model, lens distortion and depth units."""

    model: CameraModel
    """Intrinsics of the (undistorted) colour image and the camera's pose in the world, metres."""
    distortion: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """OpenCV distortion coefficients of the original images (empty or all zero: none)."""
    depth_unit_m: float | None = None
    """Metres per stored unit of the depth image; None: 0.001 for integer images, 1.0 for float."""

    @property
    def distorted(self) -> bool:
        """The original images carry lens distortion (they are undistorted before the warp)."""
        return bool(np.any(np.asarray(self.distortion) != 0.0))

    def depth_scale_m(self, dtype: np.dtype) -> float:
        """Metres per unit of a depth image of ``dtype`` (``depth_unit_m`` or its default)."""
        if self.depth_unit_m is not None:
            return self.depth_unit_m
        return 0.001 if np.issubdtype(dtype, np.integer) else 1.0

    def project(self, points_world: np.ndarray) -> np.ndarray:
        """(..., 3) world points, metres -> (..., 2) pixels (row, col) of the ORIGINAL image.

        With lens distortion the points are projected through it (OpenCV's model), so the pixels
        are those of the image as the camera took it.
        """
        points = np.asarray(points_world, np.float64)
        if not self.distorted:
            return world_to_pixel(self.model, points)
        import cv2

        camera_from_world = np.linalg.inv(self.model.world_from_camera)
        rvec, _ = cv2.Rodrigues(camera_from_world[:3, :3])
        uv, _ = cv2.projectPoints(points.reshape(-1, 1, 3), rvec, camera_from_world[:3, 3],
                                  np.asarray(self.model.intrinsics, np.float64),
                                  np.asarray(self.distortion, np.float64))
        uv = uv.reshape(*points.shape[:-1], 2)
        return np.stack([uv[..., 1], uv[..., 0]], axis=-1)


def camera_file_dict(model: CameraModel, *, distortion: np.ndarray | None = None,
                     depth_unit_m: float | None = None) -> dict[str, Any]:
    """The ``CAMERA.json`` object of a camera model (write it with :func:`json.dump`)."""
    data: dict[str, Any] = {
        "format": CAMERA_FORMAT,
        "width": int(model.width),
        "height": int(model.height),
        "intrinsics": np.asarray(model.intrinsics, np.float64).tolist(),
        "world_from_camera": np.asarray(model.world_from_camera, np.float64).tolist(),
    }
    if distortion is not None:
        data["distortion"] = np.asarray(distortion, np.float64).tolist()
    if depth_unit_m is not None:
        data["depth_unit_m"] = float(depth_unit_m)
    return data


def load_camera_file(path: Path | str) -> RealCamera:
    """Read and check a ``CAMERA.json``.

    Raises:
        ConfigError: In one line: the file is missing, not JSON, lacks a key, has an unknown
            key, or holds a value of the wrong shape or out of range (a pose that is not rigid,
            a camera below the table or looking up).

    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"camera file {path} not found; give --camera CAMERA.json "
                          "(docs/realworld.md describes its format)")
    try:
        data = json.loads(path.read_text())
    except (ValueError, UnicodeDecodeError) as error:
        raise ConfigError(f"camera file {path} is not valid JSON ({error}); fix the file "
                          "(docs/realworld.md has an example)") from None
    return parse_camera(data, where=f"camera file {path}")


def parse_camera(data: Any, *, where: str = "camera file") -> RealCamera:
    """The :class:`RealCamera` of a parsed ``CAMERA.json`` object (checked as :func:`load_camera_file`)."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where} must hold one JSON object with the keys {', '.join(_KEYS[2:6])}")
    unknown = [str(k) for k in data if k not in _KEYS]
    if unknown:
        raise ConfigError(f"{where}: unknown key '{unknown[0]}'; known keys: {', '.join(_KEYS)}")
    missing = [k for k in ("width", "height", "intrinsics", "world_from_camera") if k not in data]
    if missing:
        raise ConfigError(f"{where} lacks '{missing[0]}'; it needs width, height, intrinsics "
                          "(3x3) and world_from_camera (4x4, metres)")
    if data.get("format", CAMERA_FORMAT) != CAMERA_FORMAT:
        raise ConfigError(f"{where}: format {data['format']!r} is not {CAMERA_FORMAT!r}; "
                          "convert the file (docs/realworld.md)")
    width, height = (_size(data[k], f"{where}: {k}") for k in ("width", "height"))
    intrinsics = _matrix(data["intrinsics"], (3, 3), f"{where}: intrinsics")
    if not (intrinsics[0, 0] > 0 and intrinsics[1, 1] > 0
            and np.allclose(intrinsics[2], [0.0, 0.0, 1.0]) and intrinsics[1, 0] == 0.0):
        raise ConfigError(f"{where}: intrinsics must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]] "
                          f"with fx, fy > 0 pixels, got {intrinsics.tolist()}")
    pose = _pose(_matrix(data["world_from_camera"], (4, 4), f"{where}: world_from_camera"), where)
    distortion = _distortion(data.get("distortion"), where)
    unit = data.get("depth_unit_m")
    if unit is not None and (isinstance(unit, bool) or not isinstance(unit, int | float)
                             or not np.isfinite(unit) or unit <= 0):
        raise ConfigError(f"{where}: depth_unit_m = {unit!r} must be a number > 0 m (0.001 for a "
                          "16-bit PNG in millimetres)")
    model = CameraModel(width=width, height=height, intrinsics=intrinsics, world_from_camera=pose)
    return RealCamera(model=model, distortion=distortion,
                      depth_unit_m=None if unit is None else float(unit))


def _size(value: Any, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(f"{where} = {value!r} must be a whole number of pixels >= 1")
    return int(value)


def _matrix(value: Any, shape: tuple[int, int], where: str) -> np.ndarray:
    try:
        matrix = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        matrix = np.zeros(0)
    if matrix.shape != shape or not np.isfinite(matrix).all():
        raise ConfigError(f"{where} must be a {shape[0]}x{shape[1]} list of finite numbers "
                          f"(rows of columns), got {json.dumps(value)[:80]}")
    return matrix


def _pose(pose: np.ndarray, where: str) -> np.ndarray:
    """The checked ``world_from_camera``: rigid, above the table, looking down at it."""
    rotation = pose[:3, :3]
    rigid = (np.abs(rotation.T @ rotation - np.eye(3)).max() < _ROTATION_TOLERANCE
             and np.linalg.det(rotation) > 0 and np.allclose(pose[3], [0.0, 0.0, 0.0, 1.0]))
    if not rigid:
        raise ConfigError(f"{where}: world_from_camera is not a rigid transform (its 3x3 rotation "
                          "must be orthonormal with determinant +1, its last row 0 0 0 1); give "
                          "the hand-eye calibration as a 4x4 matrix in metres")
    if pose[2, 3] <= 0.0 or rotation[2, 2] >= 0.0:
        raise ConfigError(f"{where}: world_from_camera puts the camera at z = {pose[2, 3]:.3f} m "
                          f"with its optical axis {np.round(rotation[:, 2], 3).tolist()}; the camera "
                          "must be above the table (z > 0) looking down at it. Is it "
                          "camera_from_world? Invert it.")
    return pose


def _distortion(value: Any, where: str) -> np.ndarray:
    if value is None:
        return np.zeros(0)
    try:
        coefficients = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        coefficients = np.zeros((0, 0))
    if (coefficients.ndim != 1 or len(coefficients) not in _DISTORTION_SIZES
            or not np.isfinite(coefficients).all()):
        raise ConfigError(f"{where}: distortion must be OpenCV's list of 4, 5, 8, 12 or 14 "
                          f"coefficients (k1 k2 p1 p2 [k3 ...]), got {json.dumps(value)[:80]}")
    return coefficients
