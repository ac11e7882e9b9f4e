"""The Cloth Funnels policy: the fling or pick-and-place of the largest weighted value."""

from __future__ import annotations

from garmentfw.valuemaps import ValueMapPolicy
from garmentfw_cloth_funnels.configuration import ENCODERS, ClothFunnelsConfig
from garmentfw_cloth_funnels.modeling import KIND_ORDER, build_inputs, build_network

__all__ = ["SHIPPED", "ClothFunnelsPolicy"]

SHIPPED = ClothFunnelsConfig.SHIPPED
"""Checkpoints shipped with the package, by name (``policy.checkpoint=cpu``)."""


class ClothFunnelsPolicy(ValueMapPolicy):
    """Cloth Funnels (:class:`garmentfw.core.Policy`): greedy over the masked weighted maps.

    Epsilon-greedy while exploring; loads ``config.checkpoint`` when set.
    """

    def __init__(self, config: ClothFunnelsConfig | None = None) -> None:
        self.config: ClothFunnelsConfig = config or ClothFunnelsConfig()
        super().__init__(self.config, build_network(self.config), build_inputs(self.config),
                         self.config.encoder_weights(), KIND_ORDER, name="cloth_funnels",
                         shipped=SHIPPED, encoders=list(ENCODERS))
