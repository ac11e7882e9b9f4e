"""A small fake simulator for unit tests of the core (never for results).

The "cloth" is a rectangular particle grid. Grasped particles follow their gripper exactly; the
others follow with a weight that falls off with their rest distance to the grasp, and settling
drops everything onto the table. Rendering rasterises the grid's triangles through the real
camera model, so masks, depth and the pixel <-> world mapping behave like a real top-down camera.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import cv2
import numpy as np

from garmentfw.camera import top_down_camera, world_to_pixel
from garmentfw.core import FrameCallback
from garmentfw.errors import SimulationError
from garmentfw.types import (
    ArmBase,
    CameraModel,
    Frame,
    GarmentCategory,
    GarmentSpec,
    GarmentTarget,
    Observation,
    PrivilegedState,
    TaskSpec,
)
from garmentfw.validation import at_least, non_negative, positive, validate

__all__ = ["FakeSimulator", "FakeSimulatorConfig", "FakeTaskSampler", "FakeTaskSamplerConfig"]

_CLOTH_RGB = (200, 60, 50)
_TABLE_RGB = (90, 90, 90)


@dataclass
class FakeSimulatorConfig:
    """Settings of the fake simulator."""

    width_m: float = field(default=0.5, metadata=positive("m"))
    """Cloth width along x, metres."""
    length_m: float = field(default=0.4, metadata=positive("m"))
    """Cloth length along y, metres."""
    spacing_m: float = field(default=0.025, metadata=positive("m"))
    """Particle spacing, metres."""
    image_size: int = field(default=128, metadata=at_least(1, "pixels"))
    """Observation width and height, pixels."""
    camera_height_m: float = field(default=2.0, metadata=positive("m"))
    """Camera height above the table, metres."""
    grasp_radius_m: float = field(default=0.03, metadata=positive("m"))
    """Particles within this horizontal distance of a grasp point are attached, metres."""
    falloff_m: float = field(default=0.08, metadata=positive("m"))
    """Rest distance over which free particles follow a gripper, metres."""
    frame_interval_s: float = field(default=0.1, metadata=positive("s"))
    """Simulated time between dense frames, seconds."""
    arm_base_x_m: float = field(default=0.765, metadata=non_negative("m"))
    """Distance of each arm base from the table centre along x, metres (``left`` at -x,
    ``right`` at +x, as in APS-Net's rig); reported in ``Observation.arms``."""
    arm_reach_m: float = field(default=0.85, metadata=positive("m"))
    """Reach of each arm on the table plane, metres (UR5: about 0.85 m); the fake's grippers
    move anywhere, but its observations report this reach."""

    def __post_init__(self) -> None:
        validate(self)


class FakeSimulator:
    """Implements :class:`garmentfw.core.Simulator` on a particle grid."""

    arms: tuple[str, ...] = ("left", "right")

    def __init__(self, config: FakeSimulatorConfig | None = None) -> None:
        self.config = config or FakeSimulatorConfig()
        c = self.config
        nx, ny = round(c.width_m / c.spacing_m) + 1, round(c.length_m / c.spacing_m) + 1
        xs = np.linspace(-c.width_m / 2, c.width_m / 2, nx)
        ys = np.linspace(-c.length_m / 2, c.length_m / 2, ny)
        gx, gy = np.meshgrid(xs, ys, indexing="xy")
        self._rest = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1).astype(np.float32)
        index = np.arange(nx * ny).reshape(ny, nx)
        quads = np.stack([index[:-1, :-1], index[:-1, 1:], index[1:, 1:], index[1:, :-1]], -1)
        quads = quads.reshape(-1, 4)
        self.triangles = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]).astype(np.int32)
        corners = {"bottom_left": index[0, 0], "bottom_right": index[0, -1],
                   "top_left": index[-1, 0], "top_right": index[-1, -1]}
        self.keypoint_groups = {name: np.array([i]) for name, i in corners.items()}
        self.camera: CameraModel = top_down_camera(
            width=c.image_size, height=c.image_size, height_m=c.camera_height_m
        )
        self._arm_bases = ArmBase.facing_pair(c.arm_base_x_m, reach_m=c.arm_reach_m)
        self._positions = self._rest.copy()
        self._grasps: dict[str, np.ndarray] = {}
        self._grippers: dict[str, np.ndarray] = {}
        self._time = 0.0
        self._task: TaskSpec | None = None
        self._target = self._make_target()

    def _make_target(self) -> GarmentTarget:
        pixels = world_to_pixel(self.camera, self._rest)
        return GarmentTarget(
            mask=self._rasterize(self._rest) > 0,
            particle_positions=self._rest.copy(),
            keypoints_world={k: self._rest[g].mean(0) for k, g in self.keypoint_groups.items()},
            keypoints_pixel={k: pixels[g].mean(0) for k, g in self.keypoint_groups.items()},
            flat_area_m2=self.config.width_m * self.config.length_m,
        )

    def reset(self, task: TaskSpec) -> Observation:
        """Crumple the grid deterministically from the task's seed and crumple record.

        The grid is squeezed to 45-75 % of its size (drawn from the seed: the fake's stand-in for
        the physics), rotated by the record's ``rotation_rad`` and translated by its translation;
        a task without a record (the fake sampler's) is rotated by an angle drawn from the seed.
        """
        self._task = task
        rng = np.random.default_rng(task.seed)
        drawn_angle, squeeze = rng.uniform(0, 2 * math.pi), rng.uniform(0.45, 0.75)
        crumple = task.crumple
        angle = drawn_angle if crumple is None else crumple.rotation_rad
        shift = (np.zeros(2) if crumple is None
                 else np.array([crumple.translate_x_m, crumple.translate_y_m]))
        rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
        xy = (self._rest[:, :2] * squeeze) @ rotation.T + shift
        xy += rng.normal(0.0, 0.01, xy.shape)
        self._positions = np.concatenate([xy, np.zeros((len(xy), 1))], 1).astype(np.float32)
        self._grasps.clear()
        self._grippers.clear()
        self._time = 0.0
        return self.observe()

    def observe(self) -> Observation:
        """Render the grid from the top-down camera."""
        coverage = self._rasterize(self._positions)
        mask = coverage > 0
        rgb = np.empty((*mask.shape, 3), np.uint8)
        rgb[:] = _TABLE_RGB
        rgb[mask] = _CLOTH_RGB
        depth = np.full(mask.shape, self.config.camera_height_m, np.float32)
        depth[mask] -= np.float32(max(float(self._positions[:, 2].mean()), 0.0) + 0.002)
        return Observation(
            rgb=rgb, depth=depth, mask=mask, camera=self.camera, state=self.state(),
            joint_positions={arm: np.zeros(6) for arm in self.arms},
            sim_time_s=self._time, target=self._target, arms=self.arm_bases(),
        )

    def arm_bases(self) -> tuple[ArmBase, ...]:
        """The arms (``arm_base_x_m``, ``arm_reach_m``), reported in every observation."""
        return self._arm_bases

    def state(self) -> PrivilegedState:
        """Particle positions and keypoints."""
        positions = self._positions.copy()
        keypoints = {k: positions[g].mean(0) for k, g in self.keypoint_groups.items()}
        return PrivilegedState(particle_positions=positions, keypoints=keypoints,
                               triangles=self.triangles)

    def grasp(self, points_world: Mapping[str, np.ndarray]) -> Mapping[str, int]:
        """Attach the particles within the grasp radius of each point."""
        counts = {}
        for arm, point in points_world.items():
            distance = np.linalg.norm(self._positions[:, :2] - np.asarray(point)[:2], axis=1)
            attached = np.flatnonzero(distance <= self.config.grasp_radius_m)
            if attached.size:
                self._grasps[arm] = attached
                self._grippers[arm] = self._positions[attached].mean(0)
            counts[arm] = int(attached.size)
        return counts

    def move(
        self,
        targets_world: Mapping[str, np.ndarray],
        *,
        speed_m_s: float,
        on_frame: FrameCallback | None = None,
    ) -> None:
        """Move grippers in straight lines; free particles follow with a falloff."""
        moving = {a: np.asarray(t, np.float64) for a, t in targets_world.items() if a in self._grippers}
        if not moving:
            return
        distance = max(float(np.linalg.norm(t - self._grippers[a])) for a, t in moving.items())
        duration = distance / max(speed_m_s, 1e-6)
        steps = max(1, math.ceil(duration / self.config.frame_interval_s))
        start = {a: self._grippers[a].copy() for a in moving}
        for k in range(1, steps + 1):
            previous = self._positions.copy()
            for arm, target in moving.items():
                new = start[arm] + (target - start[arm]) * k / steps
                delta = new - self._grippers[arm]
                self._positions += (self._follow_weights(arm)[:, None] * delta).astype(np.float32)
                self._grippers[arm] = new
            self._check(previous)
            self._time += duration / steps
            if on_frame is not None:
                on_frame(self._frame())

    def _follow_weights(self, arm: str) -> np.ndarray:
        rest = self._rest[:, :2]
        grasped = rest[self._grasps[arm]]
        nearest = np.min(np.linalg.norm(rest[:, None, :] - grasped[None, :, :], axis=2), axis=1)
        return np.exp(-((nearest / self.config.falloff_m) ** 2))

    def release(self, arms: tuple[str, ...] | None = None) -> None:
        """Detach the named grippers (all when None)."""
        for arm in list(self._grasps) if arms is None else arms:
            self._grasps.pop(arm, None)
            self._grippers.pop(arm, None)

    def settle(self, *, max_time_s: float, on_frame: FrameCallback | None = None) -> None:
        """Drop every free particle onto the table."""
        held = np.zeros(len(self._positions), bool)
        for attached in self._grasps.values():
            held[attached] = True
        self._positions[~held, 2] = 0.0
        self._time += min(max_time_s, 0.5)
        if on_frame is not None:
            on_frame(self._frame())

    def close(self) -> None:
        """Nothing to release."""

    def _frame(self) -> Frame:
        return Frame(
            sim_time_s=self._time, particle_positions=self._positions.copy(),
            gripper_positions={a: p.copy() for a, p in self._grippers.items()},
            joint_positions={arm: np.zeros(6) for arm in self.arms},
        )

    def _check(self, previous: np.ndarray) -> None:
        if not np.isfinite(self._positions).all():
            self._positions = previous
            task = self._task.task_id if self._task else "?"
            raise SimulationError(f"fake simulation of task {task} produced NaN at t={self._time:.2f} s")

    def _rasterize(self, positions: np.ndarray) -> np.ndarray:
        size = (self.camera.height, self.camera.width)
        canvas = np.zeros(size, np.uint8)
        pixels = world_to_pixel(self.camera, positions)[:, ::-1]  # (col, row) for OpenCV
        polygons = np.round(pixels[self.triangles] * 16).astype(np.int32)
        cv2.fillPoly(canvas, list(polygons), 1, lineType=cv2.LINE_8, shift=4)
        return canvas


@dataclass
class FakeTaskSamplerConfig:
    """Settings of the fake task sampler."""

    count: int = field(default=10, metadata=at_least(1))
    """Number of distinct tasks; task i has seed ``base_seed + i``."""
    base_seed: int = field(default=0, metadata=at_least(0))
    """Seed of the first task."""

    def __post_init__(self) -> None:
        validate(self)


class FakeTaskSampler:
    """Fake towel tasks for the fake simulator."""

    def __init__(self, config: FakeTaskSamplerConfig | None = None) -> None:
        self.config = config or FakeTaskSamplerConfig()

    def __len__(self) -> int:
        return self.config.count

    def sample(self, rng: np.random.Generator) -> TaskSpec:
        """One of the ``count`` tasks, chosen by ``rng``."""
        return self[int(rng.integers(self.config.count))]

    def __getitem__(self, index: int) -> TaskSpec:
        """Task ``index`` (evaluation order)."""
        seed = self.config.base_seed + index
        garment = GarmentSpec(category=GarmentCategory.TOWEL, shape_id=f"fake/towel/{index:04d}")
        return TaskSpec(task_id=f"fake/{index:04d}", seed=seed, garment=garment)
