"""One step of an episode: execute a primitive action, measure the state after it, score it.

The evaluation loop (:func:`garmentfw.rollout.run_episode`) and the Gymnasium environment
(:class:`garmentfw.gym.UnfoldEnv`) both step through :func:`take_step`, so a step means the
same in both: the primitive executes on the simulator, the metrics measure the observation
after it, the reward scores ``before -> after``, and the success condition reads the metrics.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from garmentfw.core import Metric, Primitive, Reward, Simulator
from garmentfw.errors import SimulationError
from garmentfw.timing import span
from garmentfw.types import Direction, Frame, Observation, PrimitiveAction, TaskSpec

__all__ = ["StepOutcome", "Success", "measure", "plain", "take_step"]


def plain(value: Any) -> Any:
    """``value`` with NumPy scalars and arrays, tuples and mappings made JSON-ready."""
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


@dataclass(frozen=True)
class Success:
    """The task's success condition: ``metric`` at least (or at most) ``threshold``."""

    metric: str
    threshold: float
    direction: Direction = Direction.HIGHER

    def __call__(self, values: Mapping[str, float]) -> bool:
        """The condition holds for the metric ``values`` of a state."""
        return self.metric in values and self.direction.reached(values[self.metric], self.threshold)


def measure(metrics: Sequence[Metric], task: TaskSpec, observation: Observation) -> dict[str, float]:
    """Every metric of one state, merged into one mapping."""
    values: dict[str, float] = {}
    with span("metrics"):
        for metric in metrics:
            values.update({k: float(v) for k, v in metric(task, observation).items()})
    return values


@dataclass(frozen=True)
class StepOutcome:
    """What one executed step did."""

    after: Observation
    """The observation after the primitive (the one before when it diverged)."""
    metrics: Mapping[str, float] = field(default_factory=dict)
    """The metrics of ``after`` (empty when it diverged)."""
    reward: float = 0.0
    """The reward of ``before -> after`` (0 without a reward, or when it diverged)."""
    terms: Mapping[str, float] = field(default_factory=dict)
    """The reward's terms."""
    reachable: bool = False
    """The arms followed the whole trajectory."""
    info: Mapping[str, Any] = field(default_factory=dict)
    """The primitive's own record of the execution (JSON-ready)."""
    terminated: bool = False
    """The success condition holds after the step."""
    diverged: str = ""
    """``diverged: <error>`` when the simulation diverged and the caller stops the episode."""


def take_step(*, sim: Simulator, primitive: Primitive, action: PrimitiveAction, task: TaskSpec,
              before: Observation, metrics: Sequence[Metric], reward: Reward | None,
              success: Success | None, stop_on_divergence: bool,
              on_frame: Callable[[Frame], None] | None = None) -> StepOutcome:
    """Execute ``action`` with ``primitive`` on ``sim`` from ``before``; measure and score it.

    Raises:
        SimulationError: The simulation diverged and ``stop_on_divergence`` is False (with it,
            the outcome's ``diverged`` says why and the state is ``before``).

    """
    try:
        with span("primitive"):
            result = primitive.execute(sim, action, on_frame=on_frame)
    except SimulationError as error:
        if not stop_on_divergence:
            raise
        return StepOutcome(after=before, diverged=f"diverged: {error}")
    after = result.observation
    values = measure(metrics, task, after)
    with span("reward"):
        value, terms = reward(task, before, after) if reward is not None else (0.0, {})
    return StepOutcome(after=after, metrics=values, reward=float(value), terms=dict(terms),
                       reachable=bool(result.reachable), info=plain(result.info),
                       terminated=success is not None and success(values))
