"""DeepLabv3 garment keypoint detection for garmentfw (see docs/keypoints.md).

Importing the package is light; torch and torchvision load with the network.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw_deeplab_keypoints.augmentation import augment as augment
    from garmentfw_deeplab_keypoints.configuration import KEYPOINTS as KEYPOINTS
    from garmentfw_deeplab_keypoints.configuration import PRESETS as PRESETS
    from garmentfw_deeplab_keypoints.configuration import DeepLabKeypointsConfig as DeepLabKeypointsConfig
    from garmentfw_deeplab_keypoints.detector import DeepLabKeypointDetector as DeepLabKeypointDetector
    from garmentfw_deeplab_keypoints.heatmaps import gaussian_heatmaps as gaussian_heatmaps
    from garmentfw_deeplab_keypoints.heatmaps import heatmap_peaks as heatmap_peaks
    from garmentfw_deeplab_keypoints.modeling import build_network as build_network
    from garmentfw_deeplab_keypoints.trainer import KeypointTrainer as KeypointTrainer

_EXPORTS = {
    "DeepLabKeypointsConfig": "garmentfw_deeplab_keypoints.configuration",
    "KEYPOINTS": "garmentfw_deeplab_keypoints.configuration",
    "PRESETS": "garmentfw_deeplab_keypoints.configuration",
    "gaussian_heatmaps": "garmentfw_deeplab_keypoints.heatmaps",
    "heatmap_peaks": "garmentfw_deeplab_keypoints.heatmaps",
    "augment": "garmentfw_deeplab_keypoints.augmentation",
    "build_network": "garmentfw_deeplab_keypoints.modeling",
    "KeypointTrainer": "garmentfw_deeplab_keypoints.trainer",
    "DeepLabKeypointDetector": "garmentfw_deeplab_keypoints.detector",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
