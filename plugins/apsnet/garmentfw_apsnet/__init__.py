"""APS-Net for garmentfw: configuration, networks, processor, policy (see docs/apsnet.md).

Importing the package is light; torch loads with :mod:`garmentfw_apsnet.modeling` and the
policy.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

_EXPORTS = {
    "APSNetConfig": "garmentfw_apsnet.configuration",
    "PRESETS": "garmentfw_apsnet.configuration",
    "NetworkPreset": "garmentfw_apsnet.configuration",
    "FactorizedValueNet": "garmentfw_apsnet.modeling",
    "build_network": "garmentfw_apsnet.modeling",
    "APSNetProcessor": "garmentfw_apsnet.processor",
    "APSNetPolicy": "garmentfw_apsnet.policy",
    "APSNetLearner": "garmentfw_apsnet.learner",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
