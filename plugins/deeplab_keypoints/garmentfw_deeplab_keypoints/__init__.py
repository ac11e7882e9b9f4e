"""DeepLabv3 garment keypoint detection for garmentfw (see docs/keypoints.md).

Importing the package is light; torch and torchvision load with the network.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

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
