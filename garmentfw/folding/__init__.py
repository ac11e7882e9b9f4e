"""Heuristic folding: fold steps from the keypoints of a flattened garment (docs/folding.md)."""

from __future__ import annotations

from garmentfw.folding.config import DEFAULT_FOLDER, HeuristicFolderConfig
from garmentfw.folding.heuristics import (
    PLANS,
    HeuristicFolder,
    assign_arms,
    fold_long_sleeve,
    fold_lower_body,
    require_keypoints,
)
from garmentfw.folding.target import (
    FOLD_SUCCESS_M,
    FoldOutcome,
    fold,
    fold_success,
    folded_target,
)

__all__ = ["DEFAULT_FOLDER", "FOLD_SUCCESS_M", "PLANS", "FoldOutcome", "HeuristicFolder", "HeuristicFolderConfig",
           "assign_arms", "fold", "fold_long_sleeve", "fold_lower_body", "fold_success", "folded_target",
           "require_keypoints"]
