"""Settings of the ``garmentfw/Unfold-v0`` environment (a frozen record; imports nothing heavy).

The component fields take the same nodes as the Hydra recipes (``recipes/config.yaml``): a
registered name (``"fake"``) or a mapping with ``name`` and config fields
(``{"name": "fake", "spacing_m": 0.02}``). The other fields are the recipe's top-level keys
that an episode needs (``max_steps``, ``success``, ``metrics``, ``on_diverge``) and the
environment's own (spatial action map, invalid actions, privileged observation).
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from garmentfw.config.schema import OnDiverge
from garmentfw.errors import ConfigError
from garmentfw.types import ByValue, FlingAssignments
from garmentfw.validation import at_least, non_negative, parse_choice, positive, validate

__all__ = ["ENV_ID", "InvalidAction", "UnfoldEnvConfig", "config_from_arguments"]

ENV_ID = "garmentfw/Unfold-v0"
"""The Gymnasium id registered by ``import garmentfw.gym``."""


class InvalidAction(enum.StrEnum, metaclass=ByValue):
    """What a step does with an action outside the spatial action mask ``M_t``.

    ``M_t`` (:mod:`garmentfw.spatial.masks`) holds the actions a spatial-action-map policy may
    choose: the pixel on the garment and inside the arms' reach, a fling's rotation within
    +-90 deg. The evaluation loop never executes anything else, because its policies choose
    inside ``M_t`` only.
    """

    REFUSE = "refuse"
    """Nothing moves: the observation is the one before, the reward is ``-invalid_penalty``,
    and the step counts against ``max_steps``."""
    EXECUTE = "execute"
    """Decode and execute it all the same, as the runner's primitives would: with
    ``on_unreachable: flag`` (their default) what the arms cannot follow is left out and the
    step reports ``reachable = False``; a grasp beside the garment grasps nothing."""


def _default_success() -> dict[str, Any]:
    return {"metric": "coverage", "threshold": 0.95}


@dataclass(frozen=True)
class UnfoldEnvConfig:
    """Everything ``gymnasium.make("garmentfw/Unfold-v0", ...)`` accepts, render mode apart.

    The defaults are those of ``recipes/eval.yaml``: the SAPIEN simulator, crumpled long
    sleeves, R_CIK, fling and pick-and-place, the ``unfold`` metrics, 10 steps, success at
    coverage >= 0.95.
    """

    sim: Any = "sapien_cloth"
    """Simulator node: a registered simulator's name or ``{"name": ..., <field>: ...}``."""
    task: Any = "crumpled"
    """Task sampler node (``fake``, ``crumpled``, ``easy``, ``stored``, or a plugin's)."""
    reward: Any = "cik"
    """Reward node; None or ``"none"``: no reward (0 each step, no terms)."""
    primitives: Any = ("fling", "pick_place")
    """Primitive names, or recipe slot -> primitive node (``{"fling": {"name": "fling",
    "settle_time_s": 0.5}}``); their order is the order of the action's ``primitive`` index.
    Only ``fling`` and ``pick_place`` primitives decode from a spatial action map."""
    metrics: tuple[str, ...] = ("unfold",)
    """Names of the metrics measured after every step (``info["metrics"]``)."""
    success: Mapping[str, Any] | None = field(default_factory=_default_success)
    """``{"metric": ..., "threshold": ...}`` as the recipe's ``success``; a step after which it
    holds is ``terminated``. None or an empty metric: only ``max_steps`` ends an episode."""
    max_steps: int = field(default=10, metadata=at_least(1, "steps"))
    """Steps (decisions) per episode; the last one is ``truncated`` unless it succeeded."""
    on_diverge: OnDiverge = OnDiverge.ERROR
    """As a recipe's (:class:`garmentfw.config.schema.OnDiverge`): ``error``, a diverging
    simulation raises :class:`garmentfw.errors.SimulationError`; ``stop``, the step is
    ``truncated`` with ``info["stopped"]`` and the state before it."""
    transforms: str = "standard"
    """Transform set of the action map (:func:`garmentfw.spatial.known_sets`)."""
    fling_assignments: FlingAssignments = FlingAssignments.BOTH
    """Fling workspace mask (:class:`~garmentfw.types.FlingAssignments`): ``both`` (the paper) or ``ordered``."""
    invalid_action: InvalidAction = InvalidAction.REFUSE
    """What a step does with an action outside ``M_t`` (:class:`InvalidAction`)."""
    invalid_penalty: float = field(default=0.0, metadata=non_negative())
    """The reward of a refused step is minus this (dimensionless, as the rewards)."""
    privileged: bool = False
    """Add the simulator's privileged state (particles, keypoints) to the observation."""
    max_particles: int = field(default=4096, metadata=at_least(1))
    """Rows of the privileged ``particles`` array (zero-padded); a task with more particles is
    refused at reset. The stored test tasks have at most 2,784 (long sleeves at 2 cm)."""
    max_keypoints: int = field(default=8, metadata=at_least(1))
    """Rows of the privileged ``keypoints`` array (zero-padded, names in the reset info)."""
    max_depth_m: float = field(default=10.0, metadata=positive("m"))
    """Upper bound of the ``depth`` space, metres; depths beyond it (or not finite) read as it."""

    def __post_init__(self) -> None:
        validate(self, path="env")
        from garmentfw.spatial import known_set

        known_set(self.transforms, "env transforms")
        object.__setattr__(self, "invalid_action",
                           parse_choice(InvalidAction, self.invalid_action, "invalid_action"))
        object.__setattr__(self, "on_diverge",
                           parse_choice(OnDiverge, self.on_diverge, "env on_diverge"))
        object.__setattr__(self, "fling_assignments",
                           parse_choice(FlingAssignments, self.fling_assignments, "env fling_assignments"))
        if isinstance(self.metrics, str):
            object.__setattr__(self, "metrics", (self.metrics,))
        object.__setattr__(self, "metrics", tuple(str(m) for m in self.metrics))


def config_from_arguments(config: UnfoldEnvConfig | None, arguments: Mapping[str, Any]) -> UnfoldEnvConfig:
    """``config`` (or the defaults) with the keyword ``arguments`` of ``gymnasium.make`` applied.

    Raises:
        ConfigError: An argument that is no field, in one line that lists the fields.

    """
    known = [f.name for f in dataclasses.fields(UnfoldEnvConfig)]
    unknown = [name for name in arguments if name not in known]
    if unknown:
        raise ConfigError(f"'{unknown[0]}' is not an argument of {ENV_ID}; its arguments: "
                          f"{', '.join(known)}, render_mode")
    return dataclasses.replace(config or UnfoldEnvConfig(), **arguments)
