"""FlingBot for garmentfw: configuration, network, policy, learner (see docs/baselines.md).

Importing the package is light; torch loads with :mod:`garmentfw_flingbot.modeling`.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

_EXPORTS = {
    "FlingBotConfig": "garmentfw_flingbot.configuration",
    "PRESETS": "garmentfw_flingbot.configuration",
    "ResidualPreset": "garmentfw_flingbot.configuration",
    "ResidualValueNet": "garmentfw_flingbot.modeling",
    "build_network": "garmentfw_flingbot.modeling",
    "FlingBotPolicy": "garmentfw_flingbot.policy",
    "FlingBotLearner": "garmentfw_flingbot.learner",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
