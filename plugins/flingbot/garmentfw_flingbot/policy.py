"""The FlingBot policy: the fling with the largest predicted coverage gain over all transforms."""

from __future__ import annotations

from garmentfw.valuemaps import ValueMapPolicy
from garmentfw_flingbot.configuration import FlingBotConfig
from garmentfw_flingbot.modeling import KIND_ORDER, build_inputs, build_network

__all__ = ["SHIPPED", "FlingBotPolicy"]

SHIPPED = FlingBotConfig.SHIPPED
"""Checkpoints shipped with the package, by name (``policy.checkpoint=cpu``)."""


class FlingBotPolicy(ValueMapPolicy):
    """FlingBot (:class:`garmentfw.core.Policy`): greedy over the masked fling value maps.

    Epsilon-greedy while exploring; loads ``config.checkpoint`` when set.
    """

    def __init__(self, config: FlingBotConfig | None = None) -> None:
        self.config: FlingBotConfig = config or FlingBotConfig()
        super().__init__(self.config, build_network(self.config), build_inputs(self.config),
                         [1.0], KIND_ORDER, name="flingbot", shipped=SHIPPED,
                         encoders=[self.config.head_name])
