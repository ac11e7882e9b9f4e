"""Policies made of other components: unfold with a policy, then fold from keypoints (docs/folding.md)."""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

_EXPORTS = {
    "UnfoldThenFoldConfig": "garmentfw.pipelines.config",
    "UnfoldThenFold": "garmentfw.pipelines.unfold_fold",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
