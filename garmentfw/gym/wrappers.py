"""The Dict action of ``garmentfw/Unfold-v0`` as one flat action, for RL libraries without Dict actions.

Stable-Baselines3, sb3-contrib and most policy-gradient code accept ``Discrete`` or
``MultiDiscrete`` actions only. :class:`FlatActions` maps either onto the environment's
``{"primitive", "transform", "pixel"}``:

- ``Discrete(P * K * H * W)``: index ``((p * K + k) * H + row) * W + col`` (C order over
  :meth:`UnfoldEnv.valid_actions`' axes); :meth:`FlatActions.action_masks` is the exact mask
  of the valid actions (sb3-contrib's ``MaskablePPO`` reads it);
- ``MultiDiscrete([P, K, H, W])`` (``factorised=True``): one categorical per axis;
  :meth:`FlatActions.action_masks` gives, per axis, the values that some valid action has
  (the concatenated per-axis masks ``MaskablePPO`` expects). Such a mask cannot say which
  combinations are valid: the environment refuses (or executes) the others as it is made to.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

__all__ = ["FlatActions"]


class FlatActions(gymnasium.ActionWrapper[dict[str, Any], Any, dict[str, Any]]):
    """A flat ``Discrete`` (or ``MultiDiscrete``) action for an ``garmentfw/Unfold-v0`` env.

    Args:
        env: The environment (made by ``gymnasium.make``, wrappers allowed).
        factorised: ``MultiDiscrete([P, K, H, W])`` instead of ``Discrete(P * K * H * W)``.

    """

    def __init__(self, env: gymnasium.Env[dict[str, Any], dict[str, Any]], *, factorised: bool = False) -> None:
        super().__init__(env)
        space = env.action_space
        assert isinstance(space, spaces.Dict), "FlatActions wraps a garmentfw/Unfold-v0 environment"
        primitive, transform, pixel = space["primitive"], space["transform"], space["pixel"]
        assert isinstance(primitive, spaces.Discrete) and isinstance(transform, spaces.Discrete)
        assert isinstance(pixel, spaces.MultiDiscrete)
        self.shape = (int(primitive.n), int(transform.n), *(int(n) for n in pixel.nvec))
        """(P, K, H, W): the axes of the flat action."""
        self.factorised = factorised
        self.action_space = (spaces.MultiDiscrete(np.array(self.shape, np.int64)) if factorised
                             else spaces.Discrete(int(np.prod(self.shape))))

    def action(self, action: Any) -> dict[str, Any]:
        """The environment's Dict action of a flat one."""
        if self.factorised:
            index = tuple(int(i) for i in np.asarray(action).reshape(4))
        else:
            index = tuple(int(i) for i in np.unravel_index(int(action), self.shape))
        p, k, row, col = index
        return {"primitive": np.int64(p), "transform": np.int64(k),
                "pixel": np.array([row, col], np.int64)}

    def action_masks(self) -> np.ndarray:
        """Valid actions of the current observation, in the flat action's layout (bool).

        ``Discrete``: (P * K * H * W,) exact. ``MultiDiscrete``: (P + K + H + W,), per axis
        whether some valid action takes that value.
        """
        valid = self.env.unwrapped.valid_actions()  # type: ignore[attr-defined]
        if not self.factorised:
            return np.asarray(valid, bool).ravel()
        marginals = [valid.any(axis=tuple(a for a in range(4) if a != axis)) for axis in range(4)]
        return np.concatenate(marginals).astype(bool)
