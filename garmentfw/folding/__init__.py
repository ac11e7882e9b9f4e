"""Heuristic folding: fold steps from the keypoints of a flattened garment (docs/folding.md)."""

from __future__ import annotations

from garmentfw.folding.config import HeuristicFolderConfig
from garmentfw.folding.heuristics import (
    PLANS,
    HeuristicFolder,
    fold_long_sleeve,
    fold_lower_body,
)

__all__ = ["PLANS", "HeuristicFolder", "HeuristicFolderConfig", "fold_long_sleeve",
           "fold_lower_body"]
