"""Settings of the unfold-then-fold policy (a plain dataclass; light import)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from garmentfw.validation import at_least, between, validate

__all__ = ["DEFAULT_FOLDER", "PRIVILEGED", "UnfoldThenFoldConfig", "component_node"]

DEFAULT_FOLDER = "heuristic"
"""The folder of a config whose ``folder`` is None."""
PRIVILEGED = "privileged"
"""``keypoints.name`` that takes the simulator's own keypoints instead of a detector's."""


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

    def __post_init__(self) -> None:
        validate(self)


def component_node(value: Any, default: str) -> dict[str, Any]:
    """A component node (``name`` and fields) of a config value.

    None gives ``default``'s node, a string the node of that name, a mapping itself.
    """
    if value is None:
        return {"name": default}
    return {str(k): v for k, v in value.items()} if isinstance(value, Mapping) else {"name": str(value)}
