"""Metrics of an observation against its garment target (the :class:`garmentfw.core.Metric`s).

Each reads the image from :class:`garmentfw.types.Observation`, the goal from
``observation.target`` (:class:`garmentfw.types.GarmentTarget`) and privileged particles and
keypoints from ``observation.state``. Keys and units:

- ``coverage``: mask area / flat area (dimensionless); ``coverage_particles``: FlingBot's grid
  coverage (dimensionless);
- ``iou``: IoU with the canonical target mask, in [0, 1];
- ``kd``: mean 3-D keypoint distance by keypoint name, metres; ``kd_px``: mean image distance,
  pixels; ``kd_norm``: ``kd / sqrt(flat area)`` (dimensionless, comparable across garment sizes);
- ``kd_sym``: ``kd`` under the best of the target's symmetric keypoint assignments (a face-down
  garment matched to its mirror image, :func:`garmentfw.metrics.keypoints.keypoint_symmetries`),
  metres: what the camera can tell; ``kd_sym_norm``: ``kd_sym / sqrt(flat area)``;
- ``particle_distance``: mean particle distance, metres;
- ``deformable_distance`` and ``rigid_distance``: Cloth Funnels' parts (dimensionless).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

from garmentfw.camera import world_to_pixel
from garmentfw.core import Metric
from garmentfw.errors import GarmentfwError
from garmentfw.metrics.config import (
    DeformableDistanceConfig,
    ParticleCoverageConfig,
    UnfoldMetricsConfig,
)
from garmentfw.metrics.image import coverage, iou
from garmentfw.metrics.keypoints import (
    keypoint_distance,
    keypoint_symmetries,
    symmetric_keypoint_distance,
)
from garmentfw.metrics.particles import deformable_distance, particle_coverage, particle_distance
from garmentfw.types import Direction, GarmentTarget, Observation, PrivilegedState, TaskSpec

__all__ = [
    "CoverageMetric",
    "DeformableDistanceMetric",
    "IoUMetric",
    "KeypointDistanceMetric",
    "MetricInputError",
    "ParticleCoverageMetric",
    "ParticleDistanceMetric",
    "UnfoldMetrics",
    "keypoint_metrics",
    "require_state",
    "require_target",
]


_UP, _DOWN = Direction.HIGHER, Direction.LOWER
_KD = {"kd": _DOWN, "kd_px": _DOWN, "kd_norm": _DOWN, "kd_sym": _DOWN, "kd_sym_norm": _DOWN}


def _directions(**keys: Direction) -> Mapping[str, Direction]:
    return MappingProxyType(keys)


class MetricInputError(GarmentfwError):
    """A metric needs an input the observation does not carry (target, privileged state)."""


def require_target(observation: Observation) -> GarmentTarget:
    """Return the observation's target, or raise :class:`MetricInputError` saying what to do."""
    if observation.target is None:
        raise MetricInputError(
            "this metric needs observation.target (the garment's canonical flat state); use a "
            "simulator that sets it or attach a GarmentTarget to the observation"
        )
    return observation.target


def observation_coverage(observation: Observation) -> float | None:
    """The observation's coverage (mask area / its target's flat area), None without a target."""
    target = observation.target
    if target is None:
        return None
    return float(coverage(observation.mask, observation.camera, target.flat_area_m2))


def require_state(observation: Observation) -> PrivilegedState:
    """Return the privileged state, or raise :class:`MetricInputError` saying what to do."""
    if observation.state is None:
        raise MetricInputError(
            "this metric needs privileged particles/keypoints (observation.state), which a real "
            "robot does not have; use image metrics (coverage, iou) instead"
        )
    return observation.state


def keypoint_metrics(observation: Observation) -> dict[str, float]:
    """``kd``, ``kd_sym`` (metres), ``kd_px`` (pixels), ``kd_norm``, ``kd_sym_norm`` of an observation."""
    target, state = require_target(observation), require_state(observation)
    kd = keypoint_distance(state.keypoints, target.keypoints_world)
    symmetries = keypoint_symmetries(target.keypoints_world, target.particle_positions)
    kd_sym = symmetric_keypoint_distance(state.keypoints, target.keypoints_world, symmetries)
    pixels = {n: world_to_pixel(observation.camera, p) for n, p in state.keypoints.items()}
    length = math.sqrt(target.flat_area_m2)
    return {
        "kd": kd,
        "kd_px": keypoint_distance(pixels, target.keypoints_pixel),
        "kd_norm": kd / length,
        "kd_sym": kd_sym,
        "kd_sym_norm": kd_sym / length,
    }


class CoverageMetric:
    """``coverage``: garment mask area on the table / the garment's flat area."""

    directions: Mapping[str, Direction] = _directions(coverage=_UP)

    def __call__(self, task: TaskSpec, observation: Observation) -> Mapping[str, float]:
        """Coverage of the observation."""
        target = require_target(observation)
        return {"coverage": coverage(observation.mask, observation.camera, target.flat_area_m2)}


class IoUMetric:
    """``iou``: intersection over union with the canonical target mask."""

    directions: Mapping[str, Direction] = _directions(iou=_UP)

    def __call__(self, task: TaskSpec, observation: Observation) -> Mapping[str, float]:
        """IoU of the observation's mask with the target mask."""
        return {"iou": iou(observation.mask, require_target(observation).mask)}


class KeypointDistanceMetric:
    """``kd``, ``kd_sym`` (m), ``kd_px`` (px), ``kd_norm``, ``kd_sym_norm``: privileged keypoints against their targets."""

    directions: Mapping[str, Direction] = _directions(**_KD)

    def __call__(self, task: TaskSpec, observation: Observation) -> Mapping[str, float]:
        """Keypoint distances of the observation."""
        return keypoint_metrics(observation)


class ParticleCoverageMetric:
    """``coverage_particles``: FlingBot's camera-independent grid coverage."""

    directions: Mapping[str, Direction] = _directions(coverage_particles=_UP)

    def __init__(self, config: ParticleCoverageConfig | None = None) -> None:
        self.config = config or ParticleCoverageConfig()

    def __call__(self, task: TaskSpec, observation: Observation) -> Mapping[str, float]:
        """Particle-grid coverage of the observation's state."""
        state, target = require_state(observation), require_target(observation)
        value = particle_coverage(
            state.particle_positions,
            target.particle_positions,
            particle_radius_m=self.config.particle_radius_m,
            grid_size=self.config.grid_size,
        )
        return {"coverage_particles": value}


class ParticleDistanceMetric:
    """``particle_distance``: mean particle distance to the target state, metres."""

    directions: Mapping[str, Direction] = _directions(particle_distance=_DOWN)

    def __call__(self, task: TaskSpec, observation: Observation) -> Mapping[str, float]:
        """Mean particle distance of the observation's state."""
        state, target = require_state(observation), require_target(observation)
        return {
            "particle_distance": particle_distance(
                state.particle_positions, target.particle_positions
            )
        }


class DeformableDistanceMetric:
    """``deformable_distance`` and ``rigid_distance`` (Cloth Funnels), dimensionless."""

    directions: Mapping[str, Direction] = _directions(deformable_distance=_DOWN, rigid_distance=_DOWN)

    def __init__(self, config: DeformableDistanceConfig | None = None) -> None:
        self.config = config or DeformableDistanceConfig()

    def __call__(self, task: TaskSpec, observation: Observation) -> Mapping[str, float]:
        """Deformable and rigid distance of the observation's state to the target."""
        state, target = require_state(observation), require_target(observation)
        result = deformable_distance(
            state.particle_positions,
            target.particle_positions,
            target.flat_area_m2,
            inlier_fraction=self.config.inlier_fraction,
            iterations=self.config.iterations,
        )
        return {"deformable_distance": result.deformable, "rigid_distance": result.rigid}


class UnfoldMetrics:
    """APS-Net's table metrics in one call, made of the single metrics above.

    Always ``coverage`` and ``iou``; with a privileged state also ``kd``, ``kd_px``, ``kd_norm``,
    ``kd_sym``, ``kd_sym_norm``,
    ``coverage_particles`` and ``particle_distance`` (skipped on a real robot).
    """

    directions: Mapping[str, Direction] = _directions(
        coverage=_UP, iou=_UP, **_KD, coverage_particles=_UP, particle_distance=_DOWN)

    def __init__(self, config: UnfoldMetricsConfig | None = None) -> None:
        self.config = config or UnfoldMetricsConfig()
        self.image: tuple[Metric, ...] = (CoverageMetric(), IoUMetric())
        self.keypoints = KeypointDistanceMetric()
        self.particles: tuple[Metric, ...] = (
            ParticleCoverageMetric(self.config.particle_coverage), ParticleDistanceMetric())

    def __call__(self, task: TaskSpec, observation: Observation) -> Mapping[str, float]:
        """Every unfolding metric the observation allows."""
        require_target(observation)
        values: dict[str, float] = {}
        for metric in self.image:
            values.update(metric(task, observation))
        state, target = observation.state, observation.target
        if state is None or target is None:
            return values
        if state.keypoints and target.keypoints_world:
            values.update(self.keypoints(task, observation))
        if self.config.particles and state.particle_positions.shape == target.particle_positions.shape:
            for metric in self.particles:
                values.update(metric(task, observation))
        return values
