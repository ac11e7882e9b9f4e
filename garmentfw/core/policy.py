"""Policy: chooses the next primitive action from an observation."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from garmentfw.types import Observation, PrimitiveAction


@runtime_checkable
class Policy(Protocol):
    """Maps observations to primitive actions."""

    def reset(self, *, seed: int) -> None:
        """Start a new episode; all randomness of the episode derives from ``seed``."""
        ...

    def act(self, observation: Observation) -> PrimitiveAction:
        """Choose the next action."""
        ...


def seeded_rng(seed: int, *streams: int) -> np.random.Generator:
    """A generator for one named stream of an episode's randomness.

    Args:
        seed: Episode seed.
        streams: Further integers that separate independent streams (e.g. a step index).

    """
    return np.random.default_rng(np.random.SeedSequence([seed, *streams]))
