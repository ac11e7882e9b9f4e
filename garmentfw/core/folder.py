"""Folder: plans a folding sequence from keypoints."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from garmentfw.types import GarmentCategory, Observation, PrimitiveAction


@runtime_checkable
class Folder(Protocol):
    """Turns keypoints of a flattened garment into fold steps."""

    def plan(
        self,
        observation: Observation,
        keypoints_world: Mapping[str, np.ndarray],
        category: GarmentCategory,
    ) -> Sequence[PrimitiveAction]:
        """Fold steps (kind ``fold_step``) in execution order; keypoints in metres."""
        ...


@runtime_checkable
class StepwiseFolder(Folder, Protocol):
    """A folder that plans one step at a time from the keypoints as they are now (closed loop)."""

    def plan_step(
        self,
        observation: Observation,
        keypoints_world: Mapping[str, np.ndarray],
        category: GarmentCategory,
        done: Sequence[PrimitiveAction],
    ) -> PrimitiveAction | None:
        """The next fold step after the steps ``done``, from keypoints found after them (metres).

        None when the fold is complete.
        """
        ...

    def step_keypoints(self, category: GarmentCategory, index: int) -> tuple[str, ...]:
        """The keypoints whose layout is checked against the garment before step ``index``."""
        ...
