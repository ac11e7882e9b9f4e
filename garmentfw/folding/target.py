"""Fold a garment with a folder's plan, its target folded state, and the paper's success test.

- :func:`fold` executes a folder's plan (``fold_step`` actions) from an observation, one step
  after the other, and returns the final state.
- :func:`folded_target` is the target of a task: its garment in the canonical flat pose (the
  observation's :class:`garmentfw.types.GarmentTarget`), folded by the same folder with the
  simulator's privileged keypoints. Any :class:`garmentfw.core.Simulator` with privileged
  state serves; the simulator is left holding the folded garment.
- :func:`fold_success`: the mean particle distance to the target below
  :data:`FOLD_SUCCESS_M` (0.03 m, the paper's criterion).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from garmentfw.core import Folder, Primitive, Simulator
from garmentfw.errors import ConfigError
from garmentfw.metrics import particle_distance
from garmentfw.types import GarmentCategory, Observation, PrimitiveAction, TaskSpec

__all__ = ["FOLD_SUCCESS_M", "FoldOutcome", "fold", "fold_success", "folded_target"]

FOLD_SUCCESS_M = 0.03
"""A fold succeeds when the mean particle distance to its target is below this, metres."""


@dataclass(frozen=True, eq=False)
class FoldOutcome:
    """What a fold did."""

    observation: Observation
    """The observation after the last step."""
    steps: tuple[PrimitiveAction, ...]
    """The fold steps, in execution order."""
    reachable: tuple[bool, ...]
    """Per step: the arms followed the whole trajectory."""

    @property
    def positions(self) -> np.ndarray:
        """(N, 3) particle positions of the folded state, metres."""
        if self.observation.state is None:
            raise ConfigError("the simulator reports no privileged state: no particle positions")
        return self.observation.state.particle_positions


def fold(sim: Simulator, observation: Observation, keypoints_world: Mapping[str, np.ndarray],
         category: GarmentCategory, folder: Folder, primitive: Primitive) -> FoldOutcome:
    """Plan with ``folder`` from the keypoints (world metres) and execute every step."""
    steps = tuple(folder.plan(observation, keypoints_world, category))
    reachable = []
    for step in steps:
        result = primitive.execute(sim, step)
        observation = result.observation
        reachable.append(bool(result.reachable))
    return FoldOutcome(observation, steps, tuple(reachable))


def folded_target(sim: Simulator, task: TaskSpec, folder: Folder, primitive: Primitive, *,
                  flat_positions: np.ndarray | None = None) -> FoldOutcome:
    """The task's garment folded from its canonical flat pose with its privileged keypoints.

    Args:
        sim: Any simulator with privileged state (left holding the folded garment).
        task: The task (its garment, mass and stiffness; its initial state is not used).
        folder: The folder whose plan makes the target.
        primitive: The ``fold_step`` primitive.
        flat_positions: (N, 3) canonical flat pose, metres (the garment's rest positions);
            None: read from the observation's target after one reset of ``task``.

    Raises:
        ConfigError: The simulator reports no target or no privileged state.

    """
    if flat_positions is None:
        target = sim.reset(task).target
        if target is None:
            raise ConfigError("the simulator reports no garment target: no canonical flat pose "
                              "to fold")
        flat_positions = target.particle_positions
    flat = sim.reset(dataclasses.replace(task, initial_positions=np.asarray(flat_positions,
                                                                            np.float32)))
    if flat.state is None:
        raise ConfigError("the simulator reports no privileged state: no keypoints to fold with")
    category = GarmentCategory(task.garment.category)
    return fold(sim, flat, flat.state.keypoints, category, folder, primitive)


def fold_success(positions: np.ndarray, target: np.ndarray) -> tuple[float, bool]:
    """(mean particle distance to the target in metres, whether it is below 0.03 m)."""
    distance = particle_distance(positions, target)
    return distance, distance < FOLD_SUCCESS_M
