"""Keypoint datasets from recorded runs and the left/right naming rule (docs/keypoints.md)."""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

_EXPORTS = {
    "TOPS": "garmentfw.keypoints.sides",
    "name_by_side": "garmentfw.keypoints.sides",
    "KeypointDataset": "garmentfw.keypoints.dataset",
    "build_keypoint_dataset": "garmentfw.keypoints.dataset",
    "keypoint_names": "garmentfw.keypoints.dataset",
    "load_keypoint_dataset": "garmentfw.keypoints.dataset",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
