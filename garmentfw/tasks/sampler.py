"""TaskSampler implementations: generated on demand, or loaded from a stored test set."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from garmentfw.errors import ConfigError
from garmentfw.tasks.config import GeneratedTasksConfig, StoredTasksConfig
from garmentfw.tasks.generate import TEST_SHAPES, TRAIN_TASKS, make_task
from garmentfw.tasks.store import dataset_dir, load_task_set, set_name
from garmentfw.types import Split, TaskSpec

__all__ = ["GeneratedTaskSampler", "StoredTaskSampler"]

_UNBOUNDED = 2**31 - 1


class GeneratedTaskSampler:
    """Draws task indices from ``rng`` and builds the tasks from their seeds.

    The returned specs carry no initial positions: the simulator crumples them (and may cache the
    result with :class:`garmentfw.tasks.InitialStateCache`).
    """

    def __init__(self, config: GeneratedTasksConfig | None = None) -> None:
        """Validate the config (unknown category or difficulty raise ConfigError)."""
        self.config = config or GeneratedTasksConfig()
        make_task(self.config.category, self.config.split, 0, difficulty=self.config.difficulty,
                  resolution_m=self.config.resolution_m)
        if self.config.split == Split.TEST and len(self) > TEST_SHAPES:
            raise ConfigError(f"task.num_tasks = {self.config.num_tasks} exceeds the test split's "
                              f"{TEST_SHAPES} tasks; use at most {TEST_SHAPES} (or null for all)")

    def sample(self, rng: np.random.Generator) -> TaskSpec:
        """Draw one task; the same generator state gives the same task."""
        return self[int(rng.integers(0, len(self) or _UNBOUNDED))]

    def __getitem__(self, index: int) -> TaskSpec:
        """The ``index``-th task (evaluation order)."""
        c = self.config
        return make_task(c.category, c.split, index, difficulty=c.difficulty,
                         resolution_m=c.resolution_m)

    def __len__(self) -> int:
        """Number of distinct tasks (the split's size when ``num_tasks`` is None), 0 when unbounded."""
        c = self.config
        if c.num_tasks is None:
            return TEST_SHAPES if c.split == Split.TEST else TRAIN_TASKS
        return max(0, int(c.num_tasks))


class StoredTaskSampler:
    """The stored held-out tasks of a category, with their settled initial positions."""

    def __init__(self, config: StoredTasksConfig | None = None) -> None:
        """Load and verify the task set.

        Raises:
            ConfigError: Missing file or checksum mismatch.

        """
        self.config = config or StoredTasksConfig()
        c = self.config
        path = Path(c.path) if c.path else dataset_dir() / set_name(c.category, Split.TEST,
                                                                     c.difficulty)
        self.tasks: list[TaskSpec] = load_task_set(path)
        if c.flat:
            from garmentfw.garments import build_mesh

            self.tasks = [dataclasses.replace(t, initial_positions=build_mesh(t.garment).rest_positions)
                          for t in self.tasks]

    def sample(self, rng: np.random.Generator) -> TaskSpec:
        """Draw one of the stored tasks uniformly."""
        return self.tasks[int(rng.integers(0, len(self.tasks)))]

    def __getitem__(self, index: int) -> TaskSpec:
        """The ``index``-th stored task (evaluation order)."""
        return self.tasks[index]

    def __len__(self) -> int:
        """Number of stored tasks (50)."""
        return len(self.tasks)
