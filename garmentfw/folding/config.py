"""Settings of the heuristic folders (a plain dataclass; light import)."""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.validation import between, validate

__all__ = ["DEFAULT_FOLDER", "HeuristicFolderConfig"]

DEFAULT_FOLDER = "heuristic"
"""The registered folder used where a recipe names none (``policy.folder`` of unfold_fold, the
fold targets of ``garmentfw fold-eval``)."""


@dataclass
class HeuristicFolderConfig:
    """Where the heuristic folds put the garment's keypoints (fractions of its own lengths)."""

    sleeve_drop: float = field(default=0.35, metadata=between(0, 1))
    """Long sleeve, first fold: a sleeve end lands this far down its side line, from the
    shoulder (0) to the bottom corner (1)."""
    sleeve_inset: float = field(default=0.25, metadata=between(0, 0.5))
    """Long sleeve, first fold: and this far in from its side line, a fraction of the
    shoulder-to-shoulder width."""
    half_fold_overshoot: float = field(default=0.0, metadata=between(-0.5, 0.5))
    """Long sleeve, second fold: the bottom corners land on the shoulders moved this far on
    along the bottom-to-shoulder direction (a fraction of that length; 0: on the shoulders)."""
    lower_fold_fraction: float = field(default=0.75, metadata=between(0, 1))
    """Pants and skirt, second fold: the waist moves this far towards the bottom (the paper:
    three quarters)."""

    def __post_init__(self) -> None:
        validate(self)
