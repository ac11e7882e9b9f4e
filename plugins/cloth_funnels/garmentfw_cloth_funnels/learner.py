"""Cloth Funnels' learner: each encoder's map of the executed primitive regresses its distance decrease."""

from __future__ import annotations

from garmentfw.valuemaps import ValueMapFitter
from garmentfw_cloth_funnels.configuration import ENCODERS, ClothFunnelsConfig
from garmentfw_cloth_funnels.modeling import KIND_ORDER, build_inputs, build_network

__all__ = ["ClothFunnelsLearner"]


class ClothFunnelsLearner(ValueMapFitter):
    """Adam on the factorized network (:class:`garmentfw.learning.SpatialLearner`)."""

    def __init__(self, config: ClothFunnelsConfig | None = None) -> None:
        self.config = config or ClothFunnelsConfig()
        encoders = [(name, term, weight) for (name, term), weight
                    in zip(ENCODERS.items(), self.config.encoder_weights(), strict=True)]
        super().__init__(self.config, build_network(self.config), build_inputs(self.config),
                         encoders, KIND_ORDER, target=self.config.target)
