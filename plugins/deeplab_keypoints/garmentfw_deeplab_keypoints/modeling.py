"""The network: torchvision's DeepLabv3 with one output channel per keypoint (heatmap logits)."""

from __future__ import annotations

import math
from pathlib import Path

import torch
from torch import nn

from garmentfw.errors import ConfigError
from garmentfw_deeplab_keypoints.configuration import PRESETS, DeepLabKeypointsConfig

__all__ = ["HEATMAP_PRIOR", "IMAGE_MEAN", "IMAGE_STD", "KeypointNet", "build_network"]

IMAGE_MEAN = (0.485, 0.456, 0.406)
"""Per-channel mean of the RGB input (ImageNet's, as torchvision's backbones expect)."""
IMAGE_STD = (0.229, 0.224, 0.225)
"""Per-channel standard deviation of the RGB input."""
HEATMAP_PRIOR = 0.01
"""Initial sigmoid output of every pixel: the output layer's bias starts at its logit, near a
Gaussian target's mean value, so training does not first spend its steps pushing a 0.5
background down (the focal-loss prior initialisation)."""


class KeypointNet(nn.Module):
    """(B, 3, H, W) RGB in [0, 1] -> (B, K, H, W) heatmap logits (sigmoid: 0-1 maps)."""

    def __init__(self, segmentation: nn.Module) -> None:
        super().__init__()
        self.segmentation = segmentation
        self.mean: torch.Tensor
        self.std: torch.Tensor
        self.register_buffer("mean", torch.tensor(IMAGE_MEAN).view(1, 3, 1, 1))
        self.register_buffer("std", torch.tensor(IMAGE_STD).view(1, 3, 1, 1))

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        """Heatmap logits at the input's resolution."""
        return self.segmentation((images - self.mean) / self.std)["out"]


def build_network(config: DeepLabKeypointsConfig, keypoints: int) -> KeypointNet:
    """DeepLabv3 of ``config.preset`` with ``keypoints`` outputs, seeded, no weights downloaded."""
    from torchvision.models import segmentation

    builder = getattr(segmentation, PRESETS[config.preset])
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(config.init_seed)
        model = builder(weights=None, weights_backbone=None, num_classes=keypoints, aux_loss=False)
        head = model.classifier[-1]
        if isinstance(head, nn.Conv2d) and head.bias is not None:
            nn.init.constant_(head.bias, math.log(HEATMAP_PRIOR / (1.0 - HEATMAP_PRIOR)))
    if config.backbone_weights:
        path = Path(config.backbone_weights).expanduser()
        if not path.is_file():
            raise ConfigError(f"keypoints.backbone_weights = {str(path)!r} is not a file; give a "
                              "torchvision backbone state_dict saved with torch.save")
        state = torch.load(path, map_location="cpu", weights_only=True)
        missing = model.backbone.load_state_dict(state, strict=False)
        if len(missing.missing_keys) == len(model.backbone.state_dict()):
            raise ConfigError(f"keypoints.backbone_weights = {str(path)!r} matches none of the "
                              f"{config.preset} backbone's parameters")
    return KeypointNet(model)
