"""Config dataclasses of the built-in rewards (plain dataclasses; light import)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CIKRewardConfig", "CoverageRewardConfig", "FunnelsRewardConfig"]


@dataclass
class CIKRewardConfig:
    """APS-Net's factorised reward ``R_CIK = alpha R_C + beta R_I + (1 - alpha - beta) R_K``."""

    alpha: float = 0.2
    """Weight of the coverage term ``R_C`` (the paper's best: 0.2)."""
    beta: float = 0.4
    """Weight of the IoU term ``R_I`` (the paper's best: 0.4)."""
    delta: bool = True
    """Return ``R_CIK(after) - R_CIK(before)`` (what the value net regresses), else
    ``R_CIK(after)``."""
    keypoint_length_m: float = 0.0
    """Length that normalises the keypoint distance in ``R_K``, metres; 0 uses
    ``sqrt(flat area)`` of the garment."""
    clip_keypoint_term: bool = True
    """Clip ``R_K`` to [-1, 0] so that all three terms share a unit range."""


@dataclass
class CoverageRewardConfig:
    """FlingBot's reward: the change of coverage (``C / C_max``)."""

    delta: bool = True
    """Return the change of coverage, else the coverage after the action."""


@dataclass
class FunnelsRewardConfig:
    """Cloth Funnels' factorised distance reward: the decrease of the weighted distance."""

    deformable_weight: float = 0.65
    """Weight of the deformable part; the rigid part gets ``1 - deformable_weight``."""
    inlier_fraction: float = 0.3
    """Alignment inlier threshold as a fraction of ``sqrt(flat area)`` (dimensionless)."""
