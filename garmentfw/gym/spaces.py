"""The environment's spaces, and a garmentfw :class:`~garmentfw.types.Observation` as their value.

Observation (a ``spaces.Dict``; H x W is the transform set's image size, 128 x 128):

- ``rgb``: (H, W, 3) uint8 colour image of the top-down camera;
- ``depth``: (H, W) float32 distance along the optical axis, metres, in ``[0, max_depth_m]``;
- ``mask``: (H, W) uint8 garment mask, 1 on the garment, 0 elsewhere (a Box of {0, 1} rather
  than a ``MultiBinary``: every RL library takes a 2-D Box);
- with ``privileged``: ``particles`` (max_particles, 3) float32 world positions, metres,
  zero-padded and clipped to +-:data:`POSITION_LIMIT_M`; ``particle_count`` (Discrete) the
  rows that hold particles; ``keypoints`` (max_keypoints, 3) float32 world positions of the
  garment's keypoints in the order of their sorted names (the reset info's
  ``keypoint_names``), zero-padded; ``keypoint_count`` (Discrete).

Action (a ``spaces.Dict``, the spatial action map's own parameterisation):

- ``primitive``: Discrete over the environment's primitives (``fling``, ``pick_place``);
- ``transform``: Discrete over the transform set (``k = i_rotation * n_scales + i_scale``);
- ``pixel``: MultiDiscrete ``(row, col)`` in transformed image ``k``, pixels.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from garmentfw.errors import ConfigError
from garmentfw.spatial import TransformSet
from garmentfw.types import Observation, PrimitiveKind

__all__ = ["POSITION_LIMIT_M", "ObservationEncoder", "action_space"]

POSITION_LIMIT_M = 10.0
"""Bound of the privileged positions, metres: the table is 1.53 m wide, so a particle this far
from its centre has left the scene (its position is clipped to the bound)."""


def action_space(kinds: Sequence[PrimitiveKind], transforms: TransformSet) -> spaces.Dict:
    """``primitive``, ``transform`` and ``pixel`` (row, col) of a spatial action map."""
    height, width = transforms.image_size
    return spaces.Dict({
        "primitive": spaces.Discrete(len(kinds)),
        "transform": spaces.Discrete(len(transforms)),
        "pixel": spaces.MultiDiscrete(np.array([height, width], np.int64)),
    })


@dataclass(frozen=True)
class ObservationEncoder:
    """Writes observations as values of its :meth:`space` (new arrays every call)."""

    image_size: tuple[int, int]
    """(height, width) of every image, pixels."""
    max_depth_m: float
    """Upper bound of ``depth``, metres."""
    privileged: bool = False
    """Add ``particles``, ``particle_count``, ``keypoints`` and ``keypoint_count``."""
    max_particles: int = 4096
    """Rows of ``particles``."""
    max_keypoints: int = 8
    """Rows of ``keypoints``."""

    def space(self) -> spaces.Dict:
        """The observation space."""
        height, width = self.image_size
        members: dict[str, spaces.Space[Any]] = {
            "rgb": spaces.Box(0, 255, (height, width, 3), np.uint8),
            "depth": spaces.Box(0.0, self.max_depth_m, (height, width), np.float32),
            "mask": spaces.Box(0, 1, (height, width), np.uint8),
        }
        if self.privileged:
            limit = POSITION_LIMIT_M
            members.update({
                "particles": spaces.Box(-limit, limit, (self.max_particles, 3), np.float32),
                "particle_count": spaces.Discrete(self.max_particles + 1),
                "keypoints": spaces.Box(-limit, limit, (self.max_keypoints, 3), np.float32),
                "keypoint_count": spaces.Discrete(self.max_keypoints + 1),
            })
        return spaces.Dict(members)

    def check(self, observation: Observation, task_id: str) -> None:
        """Refuse an observation the space cannot hold.

        Raises:
            ConfigError: Images of another size than the transform set's, a privileged
                observation without a state, or more particles or keypoints than the rows.

        """
        shape = tuple(observation.rgb.shape[:2])
        if shape != tuple(self.image_size):
            raise ConfigError(f"the simulator renders {shape[0]} x {shape[1]} images but the transform "
                              f"set works on {self.image_size[0]} x {self.image_size[1]}; give the "
                              "simulator a camera of that size (e.g. sim.image_size, sim.camera.width)")
        if not self.privileged:
            return
        state = observation.state
        if state is None:
            raise ConfigError("the simulator gives no privileged state; make the env with privileged=False")
        count, keypoints = len(state.particle_positions), len(state.keypoints)
        if count > self.max_particles:
            raise ConfigError(f"task {task_id} has {count} particles, more than max_particles = "
                              f"{self.max_particles}; make the env with max_particles >= {count}")
        if keypoints > self.max_keypoints:
            raise ConfigError(f"task {task_id} has {keypoints} keypoints, more than max_keypoints = "
                              f"{self.max_keypoints}; make the env with max_keypoints >= {keypoints}")

    def encode(self, observation: Observation) -> dict[str, Any]:
        """The observation as a value of :meth:`space` (checked with :meth:`check` first)."""
        depth = np.nan_to_num(np.asarray(observation.depth, np.float32), nan=self.max_depth_m,
                              posinf=self.max_depth_m, neginf=0.0)
        value: dict[str, Any] = {
            "rgb": np.array(observation.rgb, np.uint8, copy=True),
            "depth": np.clip(depth, 0.0, self.max_depth_m).astype(np.float32),
            "mask": np.asarray(observation.mask, bool).astype(np.uint8),
        }
        if self.privileged and observation.state is not None:
            state = observation.state
            particles = np.zeros((self.max_particles, 3), np.float32)
            positions = np.asarray(state.particle_positions, np.float32)
            particles[:len(positions)] = np.clip(positions, -POSITION_LIMIT_M, POSITION_LIMIT_M)
            keypoints = np.zeros((self.max_keypoints, 3), np.float32)
            for row, name in enumerate(self.keypoint_names(observation)):
                keypoints[row] = np.clip(np.asarray(state.keypoints[name], np.float32).reshape(3),
                                         -POSITION_LIMIT_M, POSITION_LIMIT_M)
            value.update({
                "particles": particles, "particle_count": np.int64(len(positions)),
                "keypoints": keypoints, "keypoint_count": np.int64(len(state.keypoints)),
            })
        return value

    @staticmethod
    def keypoint_names(observation: Observation) -> tuple[str, ...]:
        """Names of the rows of ``keypoints``: the state's keypoints, sorted."""
        return tuple(sorted(observation.state.keypoints)) if observation.state is not None else ()
