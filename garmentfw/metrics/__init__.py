"""Garment metrics: coverage, IoU, keypoint distance, particle distance, deformable distance.

Array functions (:mod:`.image`, :mod:`.keypoints`, :mod:`.particles`) take plain arrays with
units in their docstrings; :mod:`.observation` wraps them as :class:`garmentfw.core.Metric`s.
"""

from garmentfw.metrics.image import coverage, iou, mask_area_m2, pixel_area_map_m2
from garmentfw.metrics.keypoints import (
    common_keypoints,
    keypoint_distance,
    keypoint_distance_sum,
    keypoint_symmetries,
    symmetric_keypoint_distance,
)
from garmentfw.metrics.observation import (
    CoverageMetric,
    DeformableDistanceMetric,
    IoUMetric,
    KeypointDistanceMetric,
    MetricInputError,
    ParticleCoverageMetric,
    ParticleDistanceMetric,
    UnfoldMetrics,
    keypoint_metrics,
    observation_coverage,
    require_state,
    require_target,
)
from garmentfw.metrics.particles import (
    Alignment,
    DeformableDistance,
    aligned_particle_distance,
    deformable_distance,
    particle_coverage,
    particle_distance,
    particle_grid_area_m2,
    particle_symmetries,
    rigid_align_2d,
    symmetric_alignment,
)

__all__ = [
    "Alignment",
    "CoverageMetric",
    "DeformableDistance",
    "DeformableDistanceMetric",
    "IoUMetric",
    "KeypointDistanceMetric",
    "MetricInputError",
    "ParticleCoverageMetric",
    "ParticleDistanceMetric",
    "UnfoldMetrics",
    "common_keypoints",
    "coverage",
    "deformable_distance",
    "iou",
    "keypoint_distance",
    "keypoint_distance_sum",
    "keypoint_metrics",
    "keypoint_symmetries",
    "observation_coverage",
    "mask_area_m2",
    "particle_coverage",
    "aligned_particle_distance",
    "particle_distance",
    "particle_grid_area_m2",
    "particle_symmetries",
    "pixel_area_map_m2",
    "require_state",
    "require_target",
    "rigid_align_2d",
    "symmetric_alignment",
    "symmetric_keypoint_distance",
]
