"""The factorized value network: E encoders, each with one decoder per primitive (pure torch).

One UNet per encoder (the reward term it predicts) and, on each encoder's features, one
decoder per primitive that outputs a one-channel value map. All encoders run as one grouped
convolution stack (``groups = E``) and all decoders as one (``groups = E x P``): the
independent networks of APS-Net and Cloth Funnels in one pass over the batch of transformed
images, which is what makes the CPU presets fast (``garmentfw bench policy``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import torch
import torch.nn.functional as F
from torch import nn

from garmentfw.errors import ConfigError
from garmentfw.valuemaps.config import UNetPreset

__all__ = ["FactorizedUNet", "load_weights", "on_device", "seeded"]

def _conv(cin: int, cout: int, groups: int, *, stride: int = 1) -> nn.Sequential:
    """3x3 grouped convolution, group norm (one group per network), ReLU."""
    return nn.Sequential(
        nn.Conv2d(cin * groups, cout * groups, 3, stride, 1, groups=groups, bias=False),
        nn.GroupNorm(groups, cout * groups),
        nn.ReLU(inplace=True),
    )


def _interleave(parts: list[torch.Tensor], groups: int) -> torch.Tensor:
    """Concatenate per-group channel blocks so that each group's channels stay contiguous."""
    b, _, h, w = parts[0].shape
    return torch.cat([p.reshape(b, groups, -1, h, w) for p in parts], 2).reshape(b, -1, h, w)


class FactorizedUNet(nn.Module):
    """Value maps of ``encoders`` x ``primitives`` networks for a batch of images.

    Input (B, C, H, W) float; output (B, encoders, primitives, H, W), the predicted change of
    each encoder's reward term for each primitive at each pixel (dimensionless). H and W must
    be divisible by ``stem_stride * 2 ** (levels - 1)``.
    """

    def __init__(self, in_channels: int, preset: UNetPreset, *, encoders: int,
                 primitives: int = 2) -> None:
        super().__init__()
        widths = preset.widths
        if len(widths) < 2:
            raise ValueError(f"a UNet needs at least two levels, got widths {widths}")
        self.encoders, self.primitives = encoders, primitives
        self.stem_stride = preset.stem_stride
        decoders = encoders * primitives
        self.stem = nn.Sequential(
            nn.Conv2d(in_channels, widths[0] * encoders, 3, preset.stem_stride, 1, bias=False),
            nn.GroupNorm(encoders, widths[0] * encoders),
            nn.ReLU(inplace=True),
        )
        self.down = nn.ModuleList(
            _conv(widths[i], widths[i + 1], encoders, stride=2) for i in range(len(widths) - 1)
        )
        self.up = nn.ModuleList(
            _conv(widths[i + 1] + widths[i], widths[i], decoders)
            for i in reversed(range(len(widths) - 1))
        )
        self.head = nn.Conv2d(widths[0] * decoders, decoders, 1, groups=decoders)

    def _per_decoder(self, features: torch.Tensor) -> torch.Tensor:
        """Repeat each encoder's channel block once per primitive (decoder group order e, p)."""
        b, c, h, w = features.shape
        per = c // self.encoders
        block = features.reshape(b, self.encoders, 1, per, h, w)
        return block.expand(b, self.encoders, self.primitives, per, h, w).reshape(b, -1, h, w)

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        """(B, C, H, W) -> (B, encoders, primitives, H, W) value maps."""
        height, width = images.shape[-2:]
        skips = [self.stem(images)]
        for layer in self.down:
            skips.append(layer(skips[-1]))
        decoders = self.encoders * self.primitives
        x = self._per_decoder(skips.pop())
        for layer in self.up:
            skip = self._per_decoder(skips.pop())
            x = F.interpolate(x, size=skip.shape[-2:], mode="bilinear", align_corners=False)
            x = layer(_interleave([x, skip], decoders))
        values = self.head(x)
        if values.shape[-2:] != (height, width):
            values = F.interpolate(values, size=(height, width), mode="bilinear",
                                   align_corners=False)
        return values.reshape(images.shape[0], self.encoders, self.primitives, height, width)


def seeded[ModuleT: nn.Module](make: Callable[[], ModuleT], seed: int) -> ModuleT:
    """``make()`` with initial weights that depend only on ``seed``.

    Torch's global RNG is left as it was.
    """
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        return make()


def on_device[ModuleT: nn.Module](network: ModuleT, device: torch.device) -> ModuleT:
    """Move a network to ``device`` with channels-last weights (faster 3x3 convs on CPUs)."""
    network.to(device)
    return network.to(memory_format=torch.channels_last)  # type: ignore[call-overload]


def load_weights(network: nn.Module, weights: Mapping[str, torch.Tensor], *, what: str) -> None:
    """Load ``state_dict`` weights (with or without the ``value.`` prefix) into ``network``.

    Raises:
        ConfigError: In one line, when the weights are of another network (another preset,
            encoders or primitives than ``what`` was trained with).

    """
    given = {k.removeprefix("value."): v for k, v in weights.items()}
    own = network.state_dict()
    missing = sorted(set(own) - set(given))
    differ = sorted(k for k in set(own) & set(given) if tuple(own[k].shape) != tuple(given[k].shape))
    if missing or differ or set(given) - set(own):
        example = (f"{differ[0]} is {tuple(given[differ[0]].shape)} there and "
                   f"{tuple(own[differ[0]].shape)} here" if differ else
                   f"{len(missing)} tensors missing, {len(set(given) - set(own))} unknown")
        raise ConfigError(f"{what} does not fit this network ({example}): it was trained with "
                          "another preset, encoders or primitives; evaluate it with the settings "
                          "it was trained with (its config.yaml)")
    network.load_state_dict(given)
