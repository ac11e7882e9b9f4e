"""Config dataclasses of the reference policies (plain dataclasses; light import)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["RandomPolicyConfig", "ScriptedPolicyConfig"]


@dataclass
class RandomPolicyConfig:
    """Uniformly random valid actions over a spatial action map's transform set."""

    fling_probability: float = 0.5
    """Probability of choosing a fling (else pick-and-place) when both have valid actions."""
    transforms: str = "apsnet"
    """Transform set preset: ``apsnet``, ``cloth_funnels`` or ``flingbot``."""
    reach_m: float = 0.85
    """Reach radius of each arm on the table plane, metres (UR5: about 0.85 m)."""
    fling_assignments: str = "ordered"
    """``both`` (the paper's mask: either arm may take either grasp) or ``ordered``."""


@dataclass
class ScriptedPolicyConfig:
    """Privileged-keypoint expert: fling at the shoulders, then place keypoints on their targets."""

    max_recentres: int = 2
    """Pick-and-places per episode that drag the garment to the table centre when the
    observation's reach maps say a fling grasp is out of reach (0 never recentres)."""
    flings: int = 1
    """Flings at the start of an episode before any pick-and-place."""
    refling_below_coverage: float = 0.0
    """Fling again while the coverage is below this (dimensionless; 0 never re-flings)."""
    max_flings: int = 3
    """Most flings in one episode."""
    fling_keypoints: tuple[str, str] = ("left_shoulder", "right_shoulder")
    """Keypoints the fling grasps; when the garment lacks them: waist, then top corners, then the
    two keypoints farthest apart."""
    buried_m: float = 0.015
    """A keypoint more than this below the cloth's top surface is not picked (the gripper
    would take the cloth lying over it), metres."""
    lift_place_m: float = 0.0
    """Height of the place point above the target keypoint, metres."""
