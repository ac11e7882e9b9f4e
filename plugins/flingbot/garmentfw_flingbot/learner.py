"""FlingBot's learner: the executed fling's value regresses the change of coverage (MSE)."""

from __future__ import annotations

from garmentfw.valuemaps import ValueMapFitter
from garmentfw_flingbot.configuration import FlingBotConfig
from garmentfw_flingbot.modeling import KIND_ORDER, build_inputs, build_network

__all__ = ["FlingBotLearner"]


class FlingBotLearner(ValueMapFitter):
    """Adam on the residual value network (:class:`garmentfw.learning.SpatialLearner`)."""

    def __init__(self, config: FlingBotConfig | None = None) -> None:
        self.config = config or FlingBotConfig()
        super().__init__(self.config, build_network(self.config), build_inputs(self.config),
                         [(self.config.head_name, self.config.reward_term, 1.0)], KIND_ORDER)
