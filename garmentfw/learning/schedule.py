"""Exploration schedules: APS-Net's decaying epsilon-greedy choice of the primitive.

APS-Net (Appendix, "Implementation details") explores with epsilon-greedy over the primitive
(fling vs pick-and-place), epsilon starting at 1 with a half-life of 5,000 steps; the paper
gives no floor, so :attr:`EpsilonSchedule.floor` defaults to 0.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

from garmentfw.errors import ConfigError
from garmentfw.validation import between, positive, validate

__all__ = ["EpsilonSchedule"]


@dataclass(frozen=True)
class EpsilonSchedule:
    """``epsilon(step) = max(floor, start * 0.5 ** (step / half_life_steps))``.

    Stateless: the value depends on the step alone, so a checkpoint stores the config
    (:meth:`state_dict`) and the step.
    """

    start: float = field(default=1.0, metadata=between(0.0, 1.0))
    """Epsilon at step 0 (probability of a random primitive), in [0, 1]."""
    half_life_steps: float = field(default=5000.0, metadata=positive("steps"))
    """Steps over which epsilon halves (learner steps, as the caller counts them)."""
    floor: float = field(default=0.0, metadata=between(0.0, 1.0))
    """Epsilon never falls below this, in [0, start]."""

    def __post_init__(self) -> None:
        validate(self)
        if self.floor > self.start:
            raise ConfigError(f"EpsilonSchedule.floor = {self.floor} must not exceed start = {self.start}")

    @classmethod
    def of_policy(cls, node: Mapping[str, Any]) -> EpsilonSchedule:
        """The schedule of a policy config node's ``epsilon_*`` fields.

        ``epsilon_start``, ``epsilon_half_life_steps`` and ``epsilon_floor``; this class's
        defaults for those the node lacks.
        """
        keys = {"start": "epsilon_start", "half_life_steps": "epsilon_half_life_steps",
                "floor": "epsilon_floor"}
        return cls(**{field: float(node[key]) for field, key in keys.items() if key in node})

    def value(self, step: int) -> float:
        """Epsilon at ``step`` (>= 0; steps before 0 count as 0)."""
        return max(self.floor, self.start * 0.5 ** (max(step, 0) / self.half_life_steps))

    def state_dict(self) -> dict[str, float]:
        """JSON-serialisable state: the config's fields."""
        return {k: float(v) for k, v in asdict(self).items()}

    @classmethod
    def from_state_dict(cls, state: Mapping[str, Any]) -> EpsilonSchedule:
        """The schedule :meth:`state_dict` describes.

        Raises:
            ConfigError: A field is missing, unknown or out of range.

        """
        known = {"start", "half_life_steps", "floor"}
        if set(state) != known:
            raise ConfigError(f"epsilon schedule state needs exactly {sorted(known)}, got {sorted(state)}")
        return cls(**{k: float(v) for k, v in state.items()})
