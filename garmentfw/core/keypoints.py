"""KeypointDetector: named garment keypoints from an observation."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

import numpy as np

from garmentfw.types import GarmentCategory, Observation


@runtime_checkable
class KeypointDetector(Protocol):
    """Finds a category's keypoints in an observation image."""

    def detect(
        self, observation: Observation, category: GarmentCategory
    ) -> Mapping[str, np.ndarray]:
        """Keypoint name -> (row, col) pixel of the observation, float."""
        ...
