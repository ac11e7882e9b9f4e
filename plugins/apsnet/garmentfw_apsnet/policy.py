"""The APS-Net policy: value maps of every transform, masks, the primitive with the larger maximum.

One decision: the masked RGB-D observation under the 80 transforms, one pass of the factorized
network, each primitive's value map ``alpha V_C + beta V_I + (1 - alpha - beta) V_K`` (the
enabled encoders' weights, :meth:`APSNetConfig.encoder_weights`), masked, the best allowed
primitive's argmax decoded (:class:`garmentfw.valuemaps.ValueMapPolicy`, which also explores
and never repeats an action that changed nothing), fling grasps snapped to the shoulders by
the Action Optimized Module.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.spatial import shoulder_keypoints
from garmentfw.types import GarmentCategory, Observation
from garmentfw.valuemaps import ValueMapPolicy
from garmentfw.valuemaps import checkpoint_path as _checkpoint_path
from garmentfw_apsnet.configuration import APSNetConfig
from garmentfw_apsnet.modeling import KIND_ORDER, build_inputs, build_network

__all__ = ["SHIPPED", "APSNetPolicy", "DetectedShoulders", "checkpoint_path",
           "privileged_shoulders_px"]

SHIPPED = APSNetConfig.SHIPPED
"""Checkpoints shipped with the package, by name (``policy.checkpoint=cpu``)."""


def checkpoint_path(name: str) -> Path:
    """A checkpoint folder: ``name`` itself when it exists, else a shipped checkpoint's."""
    return _checkpoint_path(name, SHIPPED)


def privileged_shoulders_px(observation: Observation) -> np.ndarray | None:
    """(2, 2) shoulder keypoints (row, col) from the simulator's keypoints, or None."""
    if observation.state is None:
        return None
    pixels = {name: world_to_pixel(observation.camera, np.asarray(point, np.float64))
              for name, point in observation.state.keypoints.items()}
    return shoulder_keypoints(pixels)


class DetectedShoulders:
    """Shoulder pixels from a registered keypoint detector (its long-sleeve keypoints)."""

    def __init__(self, name: str, checkpoint: str | None) -> None:
        from garmentfw import registry
        from garmentfw.registry import ComponentKind

        found = registry.get(ComponentKind.KEYPOINT_DETECTOR, name)
        config_class = found.factory.config
        takes_checkpoint = (config_class is not None and dataclasses.is_dataclass(config_class)
                            and "checkpoint" in {f.name for f in dataclasses.fields(config_class)})
        config = config_class(checkpoint=checkpoint) if takes_checkpoint and config_class else None
        self.detector = found.factory.build(config)

    def __call__(self, observation: Observation) -> np.ndarray | None:
        """(2, 2) shoulders (row, col) the detector finds, or None when it misses one."""
        return shoulder_keypoints(self.detector.detect(observation, GarmentCategory.LONG_SLEEVE))


class APSNetPolicy(ValueMapPolicy):
    """APS-Net (:class:`garmentfw.core.Policy`); loads ``config.checkpoint`` when set."""

    def __init__(self, config: APSNetConfig | None = None) -> None:
        self.config: APSNetConfig = config or APSNetConfig()
        weights = [w for _, w in self.config.active_encoders()]
        shoulders: Callable[[Observation], np.ndarray | None] | None = None
        if self.config.aom:
            shoulders = (privileged_shoulders_px if self.config.keypoint_source == "privileged"
                         else DetectedShoulders(self.config.keypoint_source,
                                                self.config.keypoint_checkpoint))
        super().__init__(self.config, build_network(self.config), build_inputs(self.config),
                         weights, KIND_ORDER, name="apsnet", shipped=SHIPPED,
                         shoulders=shoulders, aom_threshold_px=self.config.aom_threshold_px,
                         encoders=[name for name, _ in self.config.active_encoders()])
