"""The DeepLabv3 keypoint detector's settings (light import, no torch).

Presets (:data:`PRESETS`): ``cpu`` is torchvision's ``deeplabv3_mobilenet_v3_large``, ``paper``
its ``deeplabv3_resnet50`` (the paper's detector). Both are built without pretrained weights
(nothing is downloaded); ``backbone_weights`` may name a local torchvision weights file.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.errors import ConfigError
from garmentfw.types import GarmentCategory
from garmentfw.validation import at_least, between, positive, validate

__all__ = ["KEYPOINTS", "PRESETS", "DeepLabKeypointsConfig"]

PRESETS = {"cpu": "deeplabv3_mobilenet_v3_large", "paper": "deeplabv3_resnet50"}
"""Preset -> torchvision segmentation model builder."""

KEYPOINTS: dict[GarmentCategory, tuple[str, ...]] = {
    GarmentCategory.LONG_SLEEVE: ("left_sleeve", "right_sleeve", "left_shoulder",
                                  "right_shoulder", "left_bottom", "right_bottom"),
    GarmentCategory.PANTS: ("left_waist", "right_waist", "left_bottom", "right_bottom"),
    GarmentCategory.SKIRT: ("left_waist", "right_waist", "left_bottom", "right_bottom"),
}
"""Category -> its keypoints, in output-channel order (the paper: 6 for long sleeves, 4 for
pants and skirts)."""


@dataclass
class DeepLabKeypointsConfig:
    """Detector and training settings (the paper's values as the ``paper`` preset's)."""

    preset: str = "cpu"
    """``cpu`` (MobileNetV3-Large backbone) or ``paper`` (ResNet-50) (:data:`PRESETS`)."""
    checkpoint: str | None = None
    """Checkpoint folder (one sub-folder per category), or the name of a shipped one (``cpu``)."""
    backbone_weights: str | None = None
    """A local torchvision weights file for the backbone (nothing is downloaded); None: random."""
    sigma_px: float = field(default=2.0, metadata=positive("px"))
    """Standard deviation of the Gaussian heatmap targets, pixels of the observation."""
    min_confidence: float = field(default=0.1, metadata=between(0, 1))
    """Detections with a lower peak are left out of :meth:`detect`'s result."""
    max_rotation_rad: float = field(default=3.14159, metadata=between(0, 3.15))
    """Augmentation: rotations drawn uniformly from +-this, radians."""
    scale_range: tuple[float, float] = (0.8, 1.2)
    """Augmentation: scales drawn uniformly from this range."""
    learning_rate: float = field(default=1e-4, metadata=positive("1"))
    """Adam learning rate (the paper: 1e-4)."""
    learning_rate_drops: tuple[int, ...] = ()
    """Epochs (0-based, counted from the start) from which the learning rate is a tenth of
    what it was; the paper: none."""
    batch_size: int = field(default=32, metadata=at_least(1))
    """Images per update (the paper: 32)."""
    epochs: int = field(default=200, metadata=at_least(1))
    """Passes over the training split (the paper: 200)."""
    device: str = "auto"
    """Torch device: ``auto`` (CUDA when present), ``cpu`` or ``cuda``."""
    init_seed: int = 0
    """Seed of the initial weights."""

    def __post_init__(self) -> None:
        validate(self)
        if self.preset not in PRESETS:
            raise ConfigError(f"keypoints.preset = {self.preset!r} is unknown; choose one of "
                              f"{sorted(PRESETS)}")
        if any(int(e) < 1 for e in self.learning_rate_drops):
            raise ConfigError(f"keypoints.learning_rate_drops = {self.learning_rate_drops}: give "
                              "epochs of 1 or more")
        low, high = self.scale_range
        if not 0 < low <= high:
            raise ConfigError(f"keypoints.scale_range = {self.scale_range}: give 0 < low <= high")
