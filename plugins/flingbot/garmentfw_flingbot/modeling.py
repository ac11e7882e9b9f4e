"""FlingBot's value network: a residual convolution stack to one fling value map (pure torch)."""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from garmentfw.spatial import transform_set
from garmentfw.types import PrimitiveKind
from garmentfw.valuemaps import ValueMapInputs, seeded
from garmentfw_flingbot.configuration import FlingBotConfig, ResidualPreset

__all__ = ["KIND_ORDER", "ResidualValueNet", "build_inputs", "build_network"]

KIND_ORDER = (PrimitiveKind.FLING,)
"""Primitive of the network's one decoder."""


class _Block(nn.Module):
    """Two 3x3 convolutions with group norm and a skip connection."""

    def __init__(self, width: int) -> None:
        super().__init__()
        self.body = nn.Sequential(
            nn.Conv2d(width, width, 3, 1, 1, bias=False), nn.GroupNorm(8, width),
            nn.ReLU(inplace=True),
            nn.Conv2d(width, width, 3, 1, 1, bias=False), nn.GroupNorm(8, width),
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.relu(x + self.body(x))


class ResidualValueNet(nn.Module):
    """(B, C, H, W) images -> (B, 1, 1, H, W) predicted coverage change of a fling per pixel.

    The layout is :class:`garmentfw.valuemaps.FactorizedUNet`'s with one encoder and one decoder.
    """

    def __init__(self, in_channels: int, preset: ResidualPreset) -> None:
        super().__init__()
        self.stem = nn.Sequential(
            nn.Conv2d(in_channels, preset.width, 3, preset.stem_stride, 1, bias=False),
            nn.GroupNorm(8, preset.width), nn.ReLU(inplace=True))
        self.blocks = nn.Sequential(*(_Block(preset.width) for _ in range(preset.blocks)))
        self.head = nn.Conv2d(preset.width, 1, 1)

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        """(B, C, H, W) -> (B, 1, 1, H, W)."""
        height, width = images.shape[-2:]
        values = self.head(self.blocks(self.stem(images)))
        if values.shape[-2:] != (height, width):
            values = F.interpolate(values, size=(height, width), mode="bilinear",
                                   align_corners=False)
        return values.reshape(images.shape[0], 1, 1, height, width)


def build_inputs(config: FlingBotConfig) -> ValueMapInputs:
    """Masked RGB-D (height above the table) under the configured transform set."""
    return ValueMapInputs(transform_set(config.transforms), height=True)


def build_network(config: FlingBotConfig) -> ResidualValueNet:
    """The network of ``config``'s preset; the initial weights depend only on ``init_seed``."""
    channels = build_inputs(config).channels
    return seeded(lambda: ResidualValueNet(channels, config.network), config.init_seed)
