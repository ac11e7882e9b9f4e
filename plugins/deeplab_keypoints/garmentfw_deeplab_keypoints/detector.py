"""The DeepLabv3 keypoint detector (:class:`garmentfw.core.KeypointDetector`).

``detect``: the observation's RGB, masked to the garment, through the category's network;
each heatmap's sub-pixel peak (:func:`.heatmaps.heatmap_peaks`) above ``min_confidence``;
left and right named by the garment's shape as it lies (:func:`garmentfw.keypoints.name_by_side`, on the
world points). ``detect_world`` gives the same keypoints in world metres, from the depth at
each peak through the camera model (:func:`garmentfw.camera.pixel_to_world_at_depth`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from garmentfw.camera import pixel_to_world_at_depth, world_to_pixel
from garmentfw.errors import ConfigError
from garmentfw.keypoints import name_by_side
from garmentfw.types import GarmentCategory, Observation
from garmentfw_deeplab_keypoints.configuration import KEYPOINTS, DeepLabKeypointsConfig
from garmentfw_deeplab_keypoints.heatmaps import heatmap_peaks
from garmentfw_deeplab_keypoints.trainer import KeypointTrainer

__all__ = ["SHIPPED", "DeepLabKeypointDetector", "masked_rgb", "masked_rgb_array"]

SHIPPED = Path(__file__).resolve().parent / "checkpoints"
"""Checkpoints shipped with the package, by name (``keypoints.checkpoint=cpu``)."""


def masked_rgb_array(rgb: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(..., H, W, 3) uint8 RGB with everything but the garment (``mask``) set to 0."""
    return np.asarray(rgb, np.uint8) * np.asarray(mask, bool)[..., None]


def masked_rgb(observation: Observation) -> np.ndarray:
    """(H, W, 3) uint8 RGB of an observation masked to its garment (the network's input)."""
    return masked_rgb_array(observation.rgb, observation.mask)


class DeepLabKeypointDetector:
    """One DeepLabv3 network per category, loaded on first use from ``config.checkpoint``."""

    def __init__(self, config: DeepLabKeypointsConfig | None = None) -> None:
        self.config = config or DeepLabKeypointsConfig()
        self._trainers: dict[GarmentCategory, KeypointTrainer] = {}

    def trainer(self, category: GarmentCategory) -> KeypointTrainer:
        """The category's network (its weights from the checkpoint when one is configured)."""
        if category not in KEYPOINTS:
            raise ConfigError(f"no keypoint detector for {category.value}; it detects "
                              f"{', '.join(c.value for c in KEYPOINTS)}")
        if category not in self._trainers:
            trainer = KeypointTrainer(self.config, category)
            if self.config.checkpoint:
                from garmentfw.learning import load_checkpoint
                from garmentfw.valuemaps import checkpoint_path

                folder = checkpoint_path(self.config.checkpoint, SHIPPED) / category.value
                state = load_checkpoint(folder, load_buffer=False)
                trainer.network.load_state_dict(dict(state.learner.weights))
            self._trainers[category] = trainer
        return self._trainers[category]

    def _peaks(self, observation: Observation, category: GarmentCategory
               ) -> dict[str, tuple[np.ndarray, float]]:
        maps = self.trainer(category).heatmaps(masked_rgb(observation)[None])[0]
        peaks, confidence = heatmap_peaks(maps)
        return {name: (peaks[k], float(confidence[k])) for k, name in enumerate(KEYPOINTS[category])
                if confidence[k] >= self.config.min_confidence}

    def detect_world(self, observation: Observation, category: GarmentCategory
                     ) -> dict[str, np.ndarray]:
        """Keypoint name -> (3,) world point, metres, named by side."""
        world = {name: pixel_to_world_at_depth(observation.camera, pixel, observation.depth)
                 for name, (pixel, _) in self._peaks(observation, category).items()}
        return name_by_side(world)

    def detect(self, observation: Observation, category: GarmentCategory
               ) -> Mapping[str, np.ndarray]:
        """Keypoint name -> (row, col) pixel of the observation, float, named by side."""
        return {name: world_to_pixel(observation.camera, point)
                for name, point in self.detect_world(observation, category).items()}
