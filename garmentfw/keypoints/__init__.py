"""Keypoint datasets from recorded runs and the left/right naming rule (docs/keypoints.md)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.keypoints.dataset import KeypointDataset as KeypointDataset
    from garmentfw.keypoints.dataset import build_keypoint_dataset as build_keypoint_dataset
    from garmentfw.keypoints.dataset import keypoint_names as keypoint_names
    from garmentfw.keypoints.dataset import load_keypoint_dataset as load_keypoint_dataset
    from garmentfw.keypoints.sides import TOPS as TOPS
    from garmentfw.keypoints.sides import name_by_side as name_by_side

_EXPORTS = {
    "TOPS": "garmentfw.keypoints.sides",
    "name_by_side": "garmentfw.keypoints.sides",
    "KeypointDataset": "garmentfw.keypoints.dataset",
    "build_keypoint_dataset": "garmentfw.keypoints.dataset",
    "keypoint_names": "garmentfw.keypoints.dataset",
    "load_keypoint_dataset": "garmentfw.keypoints.dataset",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
