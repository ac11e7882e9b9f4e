"""Cloth Funnels for garmentfw: configuration, network, policy, learner (see docs/baselines.md).

Importing the package is light; torch loads with :mod:`garmentfw_cloth_funnels.modeling`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw_cloth_funnels.configuration import ENCODERS as ENCODERS
    from garmentfw_cloth_funnels.configuration import PRESETS as PRESETS
    from garmentfw_cloth_funnels.configuration import ClothFunnelsConfig as ClothFunnelsConfig
    from garmentfw_cloth_funnels.learner import ClothFunnelsLearner as ClothFunnelsLearner
    from garmentfw_cloth_funnels.modeling import build_network as build_network
    from garmentfw_cloth_funnels.policy import ClothFunnelsPolicy as ClothFunnelsPolicy

_EXPORTS = {
    "ClothFunnelsConfig": "garmentfw_cloth_funnels.configuration",
    "ENCODERS": "garmentfw_cloth_funnels.configuration",
    "PRESETS": "garmentfw_cloth_funnels.configuration",
    "build_network": "garmentfw_cloth_funnels.modeling",
    "ClothFunnelsPolicy": "garmentfw_cloth_funnels.policy",
    "ClothFunnelsLearner": "garmentfw_cloth_funnels.learner",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
