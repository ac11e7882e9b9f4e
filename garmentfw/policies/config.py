"""Config dataclasses of the core's policies (plain dataclasses; light import)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from garmentfw.types import FlingAssignments
from garmentfw.validation import at_least, between, non_negative, validate

__all__ = ["PRIVILEGED", "RandomPolicyConfig", "ScriptedPolicyConfig", "UnfoldThenFoldConfig"]


@dataclass
class RandomPolicyConfig:
    """Uniformly random valid actions over a spatial action map's transform set.

    The arms and their reach come from the observation (:attr:`Observation.arms`,
    :attr:`Observation.reach_maps`).
    """

    fling_probability: float = field(default=0.5, metadata=between(0, 1))
    """Probability of choosing a fling (else pick-and-place) when both have valid actions."""
    transforms: str = "standard"
    """Transform set name (:func:`garmentfw.spatial.known_sets`: ``standard`` or a plugin's)."""
    fling_assignments: FlingAssignments = FlingAssignments.ORDERED
    """Fling workspace mask (:class:`~garmentfw.types.FlingAssignments`): ``both`` (the paper's) or ``ordered``."""

    def __post_init__(self) -> None:
        validate(self)
        from garmentfw.spatial import known_set

        known_set(self.transforms, "policy.transforms")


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


PRIVILEGED = "privileged"
"""``keypoints.name`` of :class:`UnfoldThenFoldConfig` that takes the simulator's own keypoints
instead of a detector's."""


@dataclass
class UnfoldThenFoldConfig:
    """Which components unfold, find the keypoints and fold, and when folding starts."""

    unfold: Any = None
    """The unfolding policy's node (a registered policy and its fields); the recipe
    ``unfold_fold`` sets it from the policy group (``policy@policy.unfold=apsnet_cpu``)."""
    keypoints: Any = None
    """None or ``{name: privileged}``: the simulator's keypoints; or a registered keypoint
    detector's node, e.g. ``{name: deeplab, checkpoint: cpu}`` (given whole: an empty default
    leaves the override free to name any detector's fields)."""
    folder: Any = None
    """None: the heuristic folder with its defaults; or a registered folder's node, e.g.
    ``{name: heuristic, sleeve_drop: 0.4}``."""
    category: str = "long_sleeve"
    """The garment category to detect and fold (the recipe sets it from ``task.category``)."""
    coverage_threshold: float = field(default=0.85, metadata=between(0, 1))
    """Folding starts once the garment's coverage (its mask against the flat area of the
    observation's target) reaches this, or after ``max_unfold_steps``."""
    max_unfold_steps: int = field(default=10, metadata=at_least(0))
    """Unfolding decisions at most."""
    fold_below_threshold: bool = False
    """Fold whatever the unfolding left after ``max_unfold_steps`` decisions; False: a garment
    still below ``coverage_threshold`` then ends its episode unfolded (``stopped: not folded:
    coverage ...``), and its fold counts as failed."""
    closed_loop: bool = True
    """Take the keypoints again before every fold step and plan that step from them (a folder
    that plans step by step, :class:`garmentfw.core.StepwiseFolder`); False, or another
    folder: the keypoints once, the whole plan from them."""
    plausibility_tolerance: float = field(default=0.35, metadata=between(0, 10))
    """Before each fold step its keypoints must lie within this fraction of the garment's own
    distances, with their left and right in one order
    (:func:`garmentfw.folding.checks.implausible`); else the episode ends there, unfolded or
    part folded, with the reason (dimensionless)."""

    def __post_init__(self) -> None:
        validate(self)
