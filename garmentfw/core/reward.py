"""Metrics and rewards: numbers computed from a task and observations."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

from garmentfw.types import Direction, Observation, TaskSpec


@runtime_checkable
class Metric(Protocol):
    """A named scalar of one state, e.g. coverage.

    ``directions`` declares, for every key the metric may return, which way is better; the
    run's summaries (best of episode, success) read it from there.
    """

    directions: Mapping[str, Direction]

    def __call__(self, task: TaskSpec, observation: Observation) -> Mapping[str, float]:
        """Metric name(s) -> value for ``observation`` of ``task``."""
        ...


@runtime_checkable
class Reward(Protocol):
    """A reward of one transition with its raw terms."""

    def __call__(
        self, task: TaskSpec, before: Observation, after: Observation
    ) -> tuple[float, Mapping[str, float]]:
        """The weighted reward and its raw terms (logged beside it)."""
        ...
