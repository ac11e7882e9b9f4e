"""TaskSampler: where tasks come from."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from garmentfw.types import TaskSpec


@runtime_checkable
class TaskSampler(Protocol):
    """Produces tasks; the same generator state gives the same task."""

    def sample(self, rng: np.random.Generator) -> TaskSpec:
        """Draw one task.

        Args:
            rng: Source of randomness; the sampler draws from nothing else.

        """
        ...

    def __len__(self) -> int:
        """Number of distinct tasks (a fixed set), or 0 for an unbounded generator."""
        ...


@runtime_checkable
class TaskSet(TaskSampler, Protocol):
    """A fixed, ordered set of tasks: an evaluation runs each once, in this order."""

    def __getitem__(self, index: int) -> TaskSpec:
        """The ``index``-th task, 0 <= index < ``len(self)``."""
        ...
