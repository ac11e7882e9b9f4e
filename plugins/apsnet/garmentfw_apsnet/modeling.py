"""APS-Net's network: three factorized UNets (coverage, IoU, keypoint), two decoders each.

The network is :class:`garmentfw.valuemaps.FactorizedUNet` with the enabled encoders of the
configuration and one decoder per primitive (fling, pick-and-place); this module only picks
its preset, input channels and initial weights.
"""

from __future__ import annotations

from garmentfw.spatial import transform_set
from garmentfw.types import PrimitiveKind
from garmentfw.valuemaps import FactorizedUNet, ValueMapInputs, seeded
from garmentfw_apsnet.configuration import APSNetConfig

__all__ = ["KIND_ORDER", "build_inputs", "build_network"]

KIND_ORDER = (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
"""Primitive of each decoder index of the network."""


def build_network(config: APSNetConfig) -> FactorizedUNet:
    """The network of ``config`` (its preset, input channels and enabled encoders), seeded.

    The initial weights depend only on ``config.init_seed``.
    """
    encoders = len(config.active_encoders())
    return seeded(lambda: FactorizedUNet(config.in_channels, config.network, encoders=encoders,
                                         primitives=len(KIND_ORDER)), config.init_seed)


def build_inputs(config: APSNetConfig) -> ValueMapInputs:
    """Masked RGB-D (height above the table), optionally the goal, under the transform set."""
    return ValueMapInputs(transform_set(config.transforms), height=True,
                          coordinate_channels=config.coordinate_channels,
                          target_channel=config.target_channel)
