"""APS-Net for garmentfw: configuration, network, policy, learner (see docs/apsnet.md).

Importing the package is light; torch loads with :mod:`garmentfw_apsnet.modeling` and the
policy.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

_EXPORTS = {
    "APSNetConfig": "garmentfw_apsnet.configuration",
    "PRESETS": "garmentfw_apsnet.configuration",
    "KIND_ORDER": "garmentfw_apsnet.modeling",
    "build_inputs": "garmentfw_apsnet.modeling",
    "build_network": "garmentfw_apsnet.modeling",
    "APSNetPolicy": "garmentfw_apsnet.policy",
    "APSNetLearner": "garmentfw_apsnet.learner",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
