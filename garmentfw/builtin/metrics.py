"""The core's metrics and rewards, registered through the same hooks as any plugin."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.metrics.config import (
    DeformableDistanceConfig,
    ParticleCoverageConfig,
    UnfoldMetricsConfig,
)
from garmentfw.registry import ComponentFactory
from garmentfw.rewards.config import CIKRewardConfig, CoverageRewardConfig, FunnelsRewardConfig

_M = "garmentfw.metrics.observation"
_R = "garmentfw.rewards.rewards"


@hookimpl
def garmentfw_register_metrics() -> dict[str, ComponentFactory]:
    """Coverage, IoU, keypoint, particle and deformable distances, and APS-Net's table set."""
    return {
        "coverage": ComponentFactory(
            target=f"{_M}:CoverageMetric", summary="mask area / flat garment area"
        ),
        "iou": ComponentFactory(
            target=f"{_M}:IoUMetric", summary="IoU with the canonical target mask"
        ),
        "keypoint_distance": ComponentFactory(
            target=f"{_M}:KeypointDistanceMetric",
            summary="mean keypoint distance to targets: kd (m), kd_px (px), kd_norm",
        ),
        "particle_coverage": ComponentFactory(
            target=f"{_M}:ParticleCoverageMetric",
            config=ParticleCoverageConfig,
            summary="FlingBot's camera-independent particle-grid coverage",
        ),
        "particle_distance": ComponentFactory(
            target=f"{_M}:ParticleDistanceMetric",
            summary="mean particle distance to the target state (m); fold success < 0.03",
        ),
        "deformable_distance": ComponentFactory(
            target=f"{_M}:DeformableDistanceMetric",
            config=DeformableDistanceConfig,
            summary="Cloth Funnels' deformable and rigid distance (/ sqrt(area))",
        ),
        "unfold": ComponentFactory(
            target=f"{_M}:UnfoldMetrics",
            config=UnfoldMetricsConfig,
            summary="coverage, iou, kd (+ particle metrics with a privileged state)",
        ),
    }


@hookimpl
def garmentfw_register_rewards() -> dict[str, ComponentFactory]:
    """APS-Net's R_CIK, FlingBot's coverage change and Cloth Funnels' distance decrease."""
    return {
        "cik": ComponentFactory(
            target=f"{_R}:CIKReward",
            config=CIKRewardConfig,
            summary="APS-Net delta R_CIK = alpha R_C + beta R_I + (1-alpha-beta) R_K",
        ),
        "coverage": ComponentFactory(
            target=f"{_R}:CoverageReward",
            config=CoverageRewardConfig,
            summary="FlingBot: change of coverage",
        ),
        "funnels": ComponentFactory(
            target=f"{_R}:FunnelsReward",
            config=FunnelsRewardConfig,
            summary="Cloth Funnels: decrease of 0.65 deformable + 0.35 rigid distance",
        ),
        "none": ComponentFactory(
            target=f"{_R}:NoReward", summary="no reward: runs measured by their metrics only"
        ),
    }
