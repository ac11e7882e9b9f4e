"""Config dataclasses of the reference policies (plain dataclasses; light import)."""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.validation import at_least, between, non_negative, validate

__all__ = ["RandomPolicyConfig", "ScriptedPolicyConfig"]


@dataclass
class RandomPolicyConfig:
    """Uniformly random valid actions over a spatial action map's transform set.

    The arms and their reach come from the observation (:attr:`Observation.arms`,
    :attr:`Observation.reach_maps`).
    """

    fling_probability: float = field(default=0.5, metadata=between(0, 1))
    """Probability of choosing a fling (else pick-and-place) when both have valid actions."""
    transforms: str = "apsnet"
    """Transform set preset: ``apsnet``, ``cloth_funnels`` or ``flingbot``."""
    fling_assignments: str = "ordered"
    """``both`` (the paper's mask: either arm may take either grasp) or ``ordered``."""

    def __post_init__(self) -> None:
        validate(self)


@dataclass
class ScriptedPolicyConfig:
    """Privileged-keypoint expert: fling at the shoulders, then place keypoints on their targets."""

    max_recentres: int = field(default=2, metadata=at_least(0))
    """Pick-and-places per episode that drag the garment to the table centre when the
    observation's reach maps say a fling grasp is out of reach (0 never recentres)."""
    flings: int = field(default=1, metadata=at_least(0))
    """Flings at the start of an episode before any pick-and-place."""
    refling_below_coverage: float = field(default=0.0, metadata=non_negative())
    """Fling again while the coverage is below this (dimensionless; 0 never re-flings, above 1
    always re-flings up to ``max_flings``)."""
    max_flings: int = field(default=3, metadata=at_least(0))
    """Most flings in one episode."""
    fling_keypoints: tuple[str, str] = ("left_shoulder", "right_shoulder")
    """Keypoints the fling grasps; when the garment lacks them: waist, then top corners, then the
    two keypoints farthest apart."""
    buried_m: float = field(default=0.015, metadata=non_negative("m"))
    """A keypoint more than this below the cloth's top surface is not picked (the gripper
    would take the cloth lying over it), metres."""
    lift_place_m: float = 0.0
    """Height of the place point above the target keypoint, metres."""

    def __post_init__(self) -> None:
        validate(self)
