"""A Gymnasium environment over garmentfw's components: ``garmentfw/Unfold-v0``.

Importing this package registers the id, so that::

    import gymnasium
    import garmentfw.gym  # noqa: F401  (registers garmentfw/Unfold-v0)

    env = gymnasium.make("garmentfw/Unfold-v0", sim="fake", task="fake", reward="cik")

builds an environment from any registered simulator, task sampler and reward (the same
component nodes as the Hydra recipes). Observations are the top-down RGB-D image and garment
mask (optionally the privileged state); actions are a spatial action map's primitive,
transform index and pixel, decoded as the learned policies decode theirs. See docs/gym.md.
The environment's modules load on first use (the registration imports only gymnasium).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import gymnasium

from garmentfw.gym.config import ENV_ID
from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.gym.actions import MapAction as MapAction
    from garmentfw.gym.config import ENV_ID as ENV_ID
    from garmentfw.gym.config import InvalidAction as InvalidAction
    from garmentfw.gym.config import UnfoldEnvConfig as UnfoldEnvConfig
    from garmentfw.gym.env import UnfoldEnv as UnfoldEnv
    from garmentfw.gym.spaces import POSITION_LIMIT_M as POSITION_LIMIT_M
    from garmentfw.gym.spaces import ObservationEncoder as ObservationEncoder
    from garmentfw.gym.spaces import action_space as action_space
    from garmentfw.gym.wrappers import FlatActions as FlatActions

_EXPORTS = {
    "ENV_ID": "garmentfw.gym.config",
    "InvalidAction": "garmentfw.gym.config",
    "UnfoldEnvConfig": "garmentfw.gym.config",
    "UnfoldEnv": "garmentfw.gym.env",
    "MapAction": "garmentfw.gym.actions",
    "ObservationEncoder": "garmentfw.gym.spaces",
    "POSITION_LIMIT_M": "garmentfw.gym.spaces",
    "action_space": "garmentfw.gym.spaces",
    "FlatActions": "garmentfw.gym.wrappers",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="garmentfw.gym.env:UnfoldEnv")
