"""Cloth Funnels' network: two factorized UNets (rigid, deformable), a fling and a place decoder each.

The network is :class:`garmentfw.valuemaps.FactorizedUNet`; this module picks its preset,
input channels (masked RGB and coordinates) and initial weights.
"""

from __future__ import annotations

from garmentfw.spatial import transform_set
from garmentfw.types import PrimitiveKind
from garmentfw.valuemaps import FactorizedUNet, ValueMapInputs, seeded
from garmentfw_cloth_funnels.configuration import ENCODERS, ClothFunnelsConfig

__all__ = ["KIND_ORDER", "build_inputs", "build_network"]

KIND_ORDER = (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
"""Primitive of each decoder index of the network."""


def build_inputs(config: ClothFunnelsConfig) -> ValueMapInputs:
    """Masked RGB (+ height when configured) and coordinates under the configured transforms."""
    return ValueMapInputs(transform_set(config.transforms), height=config.height,
                          coordinate_channels=config.coordinate_channels)


def build_network(config: ClothFunnelsConfig) -> FactorizedUNet:
    """The network of ``config``'s preset; the initial weights depend only on ``init_seed``."""
    channels = build_inputs(config).channels
    return seeded(lambda: FactorizedUNet(channels, config.network, encoders=len(ENCODERS),
                                         primitives=len(KIND_ORDER)), config.init_seed)
