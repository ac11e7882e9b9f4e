"""Registration of the DeepLabv3 keypoint detector (hook implementations only; light)."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory
from garmentfw_deeplab_keypoints.configuration import DeepLabKeypointsConfig


@hookimpl
def garmentfw_register_keypoint_detectors() -> dict[str, ComponentFactory]:
    """``keypoints=deeplab``."""
    return {
        "deeplab": ComponentFactory(
            target="garmentfw_deeplab_keypoints.detector:DeepLabKeypointDetector",
            config=DeepLabKeypointsConfig,
            summary="DeepLabv3 heatmaps per category, sub-pixel peaks, world points from depth"),
    }
