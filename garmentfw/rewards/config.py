"""Config dataclasses of the built-in rewards (plain dataclasses; light import)."""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.errors import ConfigError
from garmentfw.metrics.config import DeformableDistanceConfig
from garmentfw.validation import between, non_negative, validate

__all__ = ["CIKRewardConfig", "CoverageRewardConfig", "FunnelsRewardConfig"]


@dataclass
class CIKRewardConfig:
    """APS-Net's factorised reward ``R_CIK = alpha R_C + beta R_I + (1 - alpha - beta) R_K``."""

    alpha: float = field(default=0.2, metadata=between(0, 1))
    """Weight of the coverage term ``R_C`` (the paper's best: 0.2)."""
    beta: float = field(default=0.4, metadata=between(0, 1))
    """Weight of the IoU term ``R_I`` (the paper's best: 0.4)."""
    delta: bool = True
    """Return ``R_CIK(after) - R_CIK(before)`` (what the value net regresses), else
    ``R_CIK(after)``."""
    keypoint_length_m: float = field(default=0.0, metadata=non_negative("m"))
    """Length that normalises the keypoint distance in ``R_K``, metres; 0 uses
    ``sqrt(flat area)`` of the garment."""
    clip_keypoint_term: bool = False
    """Clip ``R_K`` to [-1, 0]. Off by default: with the symmetric keypoint distance the crumpled
    test piles span -0.5 to -1.3, and a clip would make the worst of them score alike."""
    keypoint_symmetry: bool = True
    """Compare each keypoint with its target under the garment's best symmetric assignment
    (``kd_sym``: a face-down garment matched to its mirror image, which the camera cannot tell
    apart); False matches by name (``kd``, the paper's)."""

    def __post_init__(self) -> None:
        validate(self)
        if self.alpha + self.beta > 1.0:  # the keypoint weight 1 - alpha - beta must not be negative
            raise ConfigError(f"{type(self).__name__}: alpha + beta = {self.alpha + self.beta:g} is out "
                              "of range: must be <= 1 (the keypoint term's weight is 1 - alpha - beta)")


@dataclass
class CoverageRewardConfig:
    """FlingBot's reward: the change of coverage (``C / C_max``)."""

    delta: bool = True
    """Return the change of coverage, else the coverage after the action."""


@dataclass
class FunnelsRewardConfig:
    """Cloth Funnels' factorised distance reward: the decrease of the weighted distance."""

    deformable_weight: float = field(default=0.65, metadata=between(0, 1))
    """Weight of the deformable part; the rigid part gets ``1 - deformable_weight``."""
    distance: DeformableDistanceConfig = field(default_factory=DeformableDistanceConfig)
    """Settings of the deformable distance metric the reward is made of."""

    def __post_init__(self) -> None:
        validate(self)
