"""Cloth Funnels for garmentfw: configuration, network, policy, learner (see docs/baselines.md).

Importing the package is light; torch loads with :mod:`garmentfw_cloth_funnels.modeling`.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

_EXPORTS = {
    "ClothFunnelsConfig": "garmentfw_cloth_funnels.configuration",
    "ENCODERS": "garmentfw_cloth_funnels.configuration",
    "PRESETS": "garmentfw_cloth_funnels.configuration",
    "build_network": "garmentfw_cloth_funnels.modeling",
    "ClothFunnelsPolicy": "garmentfw_cloth_funnels.policy",
    "ClothFunnelsLearner": "garmentfw_cloth_funnels.learner",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
