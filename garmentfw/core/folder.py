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
