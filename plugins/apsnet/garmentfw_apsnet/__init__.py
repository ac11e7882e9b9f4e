"""APS-Net for garmentfw: configuration, network, policy, learner (see docs/apsnet.md).

Importing the package is light; torch loads with :mod:`garmentfw_apsnet.modeling` and the
policy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw_apsnet.configuration import PRESETS as PRESETS
    from garmentfw_apsnet.configuration import APSNetConfig as APSNetConfig
    from garmentfw_apsnet.learner import APSNetLearner as APSNetLearner
    from garmentfw_apsnet.modeling import KIND_ORDER as KIND_ORDER
    from garmentfw_apsnet.modeling import build_inputs as build_inputs
    from garmentfw_apsnet.modeling import build_network as build_network
    from garmentfw_apsnet.policy import APSNetPolicy as APSNetPolicy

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
