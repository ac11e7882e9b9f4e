"""``random``: a uniformly random valid action of the spatial action maps (a baseline)."""

from __future__ import annotations

from garmentfw.core import seeded_rng
from garmentfw.policies.config import RandomPolicyConfig
from garmentfw.spatial import ActionMasks, observation_masks, sample_valid_action, transform_set
from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind

__all__ = ["RandomPolicy"]


class RandomPolicy:
    """Uniformly random valid actions of the spatial action maps.

    Chooses fling with probability ``fling_probability`` (else pick-and-place), then a
    transform and pixel uniformly among that primitive's valid actions (``M_t``). Falls back to
    the other primitive when the chosen one has no valid action; raises
    :class:`garmentfw.spatial.NoValidActionError` when neither has one.
    """

    def __init__(self, config: RandomPolicyConfig | None = None) -> None:
        self.config = config or RandomPolicyConfig()
        if not 0.0 <= self.config.fling_probability <= 1.0:
            from garmentfw.errors import ConfigError

            raise ConfigError(
                f"fling_probability must lie in [0, 1], got {self.config.fling_probability}"
            )
        self.transforms = transform_set(self.config.transforms)
        self._rng = seeded_rng(0)
        self._cache: tuple[Observation, ActionMasks] | None = None

    def reset(self, *, seed: int) -> None:
        """Start an episode: the action stream derives from ``seed``."""
        self._rng = seeded_rng(seed)

    def masks(self, observation: Observation) -> ActionMasks:
        """Spatial action masks of ``observation`` (the last one is cached)."""
        if self._cache is not None and self._cache[0] is observation:
            return self._cache[1]
        masks = observation_masks(
            self.transforms, observation, fling_assignments=self.config.fling_assignments
        )
        self._cache = (observation, masks)
        return masks

    def act(self, observation: Observation) -> PrimitiveAction:
        """Sample a valid action uniformly."""
        masks = self.masks(observation)
        wants_fling = self._rng.random() < self.config.fling_probability
        order = [PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE]
        if not wants_fling:
            order.reverse()
        return sample_valid_action(
            self.transforms, observation, masks, order, self._rng,
            info={"policy": "random", "wanted_fling": bool(wants_fling)},
        )
