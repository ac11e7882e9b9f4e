"""APS-Net's learner: each encoder's head of the executed primitive regresses its reward change.

``per_encoder`` (the default): encoder ``e`` regresses its own term's change (``delta_r_c``,
``delta_r_i``, ``delta_r_k`` of :class:`garmentfw.rewards.CIKReward`), so each encoder learns
what its name says and the weights ``alpha, beta`` only act at decision time (the Table 3 grid
and the ablations then change the decision, not what was learned). ``weighted``: the weighted
value regresses ``delta_r_cik``, as Appendix A's loss writes it. The step itself is
:class:`garmentfw.valuemaps.ValueMapFitter`'s.
"""

from __future__ import annotations

from garmentfw.valuemaps import ValueMapFitter
from garmentfw_apsnet.configuration import APSNetConfig
from garmentfw_apsnet.modeling import KIND_ORDER, build_inputs, build_network

__all__ = ["AFTER_TERMS", "TERMS", "APSNetLearner"]

TERMS = {"coverage": "delta_r_c", "iou": "delta_r_i", "keypoint": "delta_r_k"}
"""Encoder -> the reward term (of :class:`garmentfw.rewards.CIKReward`) it predicts."""
AFTER_TERMS = {"coverage": "r_c", "iou": "r_i", "keypoint": "r_k"}
"""Encoder -> the term it predicts with ``regress=after`` (the value after the action)."""


class APSNetLearner(ValueMapFitter):
    """Adam on the factorized network (:class:`garmentfw.learning.SpatialLearner`)."""

    def __init__(self, config: APSNetConfig | None = None) -> None:
        self.config = config or APSNetConfig()
        terms = AFTER_TERMS if self.config.regress == "after" else TERMS
        encoders = [(name, terms[name], weight) for name, weight in self.config.active_encoders()]
        super().__init__(self.config, build_network(self.config), build_inputs(self.config),
                         encoders, KIND_ORDER, target=self.config.target)
