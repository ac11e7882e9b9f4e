"""FlingBot for garmentfw: configuration, network, policy, learner (see docs/baselines.md).

Importing the package is light; torch loads with :mod:`garmentfw_flingbot.modeling`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw_flingbot.configuration import PRESETS as PRESETS
    from garmentfw_flingbot.configuration import FlingBotConfig as FlingBotConfig
    from garmentfw_flingbot.configuration import ResidualPreset as ResidualPreset
    from garmentfw_flingbot.learner import FlingBotLearner as FlingBotLearner
    from garmentfw_flingbot.modeling import ResidualValueNet as ResidualValueNet
    from garmentfw_flingbot.modeling import build_network as build_network
    from garmentfw_flingbot.policy import FlingBotPolicy as FlingBotPolicy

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
