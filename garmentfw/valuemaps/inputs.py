"""Observation <-> tensors: the masked image channels under every transform of the set.

The input of one observation is its RGB (0-1) and, optionally, its height above the table (in
units of :data:`HEIGHT_SCALE_M`), both multiplied by the garment mask (the garment segmented,
the background zero), optionally the goal pose's mask (1 inside), all warped together, and
optionally two coordinate channels appended after the transform. Without the goal channel the
input of a garment turned by a, under the transform that undoes the turn, equals the unturned
garment's under the identity, so nothing that depends on the garment's pose in the world (its IoU with
the goal, its keypoints' distance to the goal's) can be read from it.
The height comes from the depth image through the camera model, so a tilted camera gives the
same input as a top-down one. A decision warps the image by all K transforms in one
``grid_sample`` call; training warps each sampled image by its own transform only.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch
import torch.nn.functional as F

from garmentfw.errors import GarmentfwError
from garmentfw.learning import Batch
from garmentfw.spatial import TransformSet, transform_images_torch
from garmentfw.types import Observation

__all__ = ["HEIGHT_SCALE_M", "MissingTargetError", "ValueMapInputs", "height_above_table"]

HEIGHT_SCALE_M = 0.1
"""Height above the table that maps to 1.0 in the height channel, metres."""


class MissingTargetError(GarmentfwError, ValueError):
    """A goal-channel input was asked for an observation or transitions without a goal mask."""


def height_above_table(intrinsics: np.ndarray, world_from_camera: np.ndarray,
                       depth_m: np.ndarray) -> np.ndarray:
    """(H, W) height above the table plane z = 0 of each pixel's surface point, metres.

    Args:
        intrinsics: (3, 3) pinhole intrinsics, pixels.
        world_from_camera: (4, 4) camera pose in the world, metres.
        depth_m: (H, W) depth along the optical axis, metres.

    """
    pose = np.asarray(world_from_camera, np.float64)
    return np.asarray(depth_m, np.float64) * _ray_rise(intrinsics, pose, np.shape(depth_m)) + pose[2, 3]


_RISES: dict[bytes, np.ndarray] = {}


def _ray_rise(intrinsics: np.ndarray, pose: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """(H, W) world z gained per metre of depth along each pixel's ray (made once per camera)."""
    intrinsics = np.asarray(intrinsics, np.float64)
    key = intrinsics.tobytes() + pose.tobytes() + np.asarray(shape, np.int64).tobytes()
    rise = _RISES.get(key)
    if rise is None:
        height, width = shape
        rows, cols = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
        rays = np.stack([cols, rows, np.ones_like(rows)], -1) @ np.linalg.inv(intrinsics).T
        rise = rays @ pose[2, :3]
        rise.setflags(write=False)
        if len(_RISES) >= 64:  # a few cameras at a time; the oldest goes
            _RISES.pop(next(iter(_RISES)))
        _RISES[key] = rise
    return rise


class ValueMapInputs:
    """Builds the network input of observations and of stored transitions.

    Args:
        transforms: The policy's transform set.
        height: Include the masked height above the table (RGB-D); False: RGB only.
        coordinate_channels: Append normalised (row, col) in [-1, 1] (CoordConv).
        target_channel: Add the goal pose's mask (:attr:`garmentfw.types.Observation.target`,
            :attr:`garmentfw.learning.Transition.target_mask`) as a channel warped with the image.

    """

    def __init__(self, transforms: TransformSet, *, height: bool = True,
                 coordinate_channels: bool = False, target_channel: bool = False) -> None:
        self.transforms = transforms
        self.height = height
        self.coordinate_channels = coordinate_channels
        self.target_channel = target_channel
        rows_px, cols_px = transforms.image_size
        rows = np.linspace(-1.0, 1.0, rows_px, dtype=np.float32)[:, None].repeat(cols_px, 1)
        cols = np.linspace(-1.0, 1.0, cols_px, dtype=np.float32)[None, :].repeat(rows_px, 0)
        self._coords = torch.from_numpy(np.stack([rows, cols]))
        self._grid = torch.from_numpy(self._normalised_grid())

    @property
    def image_channels(self) -> int:
        """Channels before the transform: 3 (RGB), + 1 with the height, + 1 with the goal."""
        return 3 + int(self.height) + int(self.target_channel)

    @property
    def channels(self) -> int:
        """Channels of the network input (the image's + 2 coordinates)."""
        return self.image_channels + (2 if self.coordinate_channels else 0)

    def _normalised_grid(self) -> np.ndarray:
        """(K, H, W, 2) sampling grid of every transform in ``grid_sample``'s (x, y) in [-1, 1]."""
        height, width = self.transforms.image_size
        grid = self.transforms.sampling_grid()
        return np.stack([2 * grid[..., 1] / (width - 1) - 1, 2 * grid[..., 0] / (height - 1) - 1],
                        -1).astype(np.float32)

    def images(self, rgb: np.ndarray, height_m: np.ndarray | None, mask: np.ndarray,
               target_mask: np.ndarray | None = None) -> np.ndarray:
        """(C, H, W) float32: masked RGB in [0, 1], masked height / :data:`HEIGHT_SCALE_M`, goal.

        The height channel is there when ``height`` is set and ``height_m`` given; the goal
        channel (1 inside the goal mask) when ``target_channel`` is set.

        Raises:
            MissingTargetError: ``target_channel`` is set and ``target_mask`` is None.

        """
        keep = np.asarray(mask, bool)
        channels = [np.asarray(rgb, np.float32).transpose(2, 0, 1) / 255.0 * keep]
        if self.height and height_m is not None:
            height = np.clip(np.asarray(height_m, np.float32), 0.0, None) / HEIGHT_SCALE_M
            channels.append((height * keep)[None])
        if self.target_channel:
            if target_mask is None:
                raise MissingTargetError(
                    "this policy's input has a goal channel (target_channel) but the observation "
                    "has no goal mask: use a simulator that sets Observation.target, or a policy "
                    "trained without target_channel")
            channels.append(np.asarray(target_mask, np.float32)[None])
        return np.concatenate(channels).astype(np.float32)

    def observation_images(self, observation: Observation) -> np.ndarray:
        """(C, H, W) input of one observation (before the transforms)."""
        camera = observation.camera
        height = (height_above_table(camera.intrinsics, camera.world_from_camera, observation.depth)
                  if self.height else None)
        target = None if observation.target is None else observation.target.mask
        return self.images(observation.rgb, height, observation.mask, target)

    def batch_images(self, batch: Batch) -> np.ndarray:
        """(B, C, H, W) input (before the transform) of a batch of stored transitions.

        Raises:
            MissingTargetError: ``target_channel`` is set and a transition of the batch has no
                goal mask (from a LeRobot dataset, or a buffer saved before goal masks were kept).

        """
        if self.target_channel and not bool(np.all(batch.get("target_known", False))):
            raise MissingTargetError(
                "this learner's input has a goal channel (target_channel) but some of its "
                "transitions have no goal mask (a LeRobot dataset holds none): train it on "
                "simulator episodes or MCAP recordings, or without target_channel")
        targets = batch.get("target_mask")
        out = []
        for i, (rgb, depth, mask, intrinsics, pose) in enumerate(zip(
                batch["rgb"], batch["depth"], batch["mask"], batch["intrinsics"],
                batch["world_from_camera"], strict=True)):
            height = height_above_table(intrinsics, pose, depth) if self.height else None
            out.append(self.images(rgb, height, mask, None if targets is None else targets[i]))
        return np.stack(out)

    def _with_coordinates(self, batch: torch.Tensor) -> torch.Tensor:
        if not self.coordinate_channels:
            return batch
        coords = self._coords.to(batch.device, batch.dtype).expand(batch.shape[0], 2, *batch.shape[2:])
        return torch.cat([batch, coords], 1)

    def decision_batch(self, observation: Observation, device: torch.device) -> torch.Tensor:
        """(K, C, H, W) input of one decision: the observation under every transform."""
        images = torch.from_numpy(self.observation_images(observation))
        warped = transform_images_torch(self.transforms, images, device=str(device))
        return self._with_coordinates(warped).contiguous(memory_format=torch.channels_last)

    def training_batch(self, images: np.ndarray | torch.Tensor,
                       transform_index: Sequence[int] | np.ndarray,
                       device: torch.device) -> torch.Tensor:
        """(B, C, H, W) input of stored images (B, C, H, W), each under its own transform."""
        batch = torch.as_tensor(images, dtype=torch.float32, device=device)
        index = torch.as_tensor(np.asarray(transform_index, np.int64), device=self._grid.device)
        grid = self._grid[index].to(device)
        warped = F.grid_sample(batch, grid, mode="bilinear", padding_mode="zeros", align_corners=True)
        return self._with_coordinates(warped).contiguous(memory_format=torch.channels_last)
