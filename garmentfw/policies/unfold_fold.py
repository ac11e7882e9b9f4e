"""Unfold, then fold: a policy that hands over from an unfolding policy to a folder.

Each decision, while the garment's coverage is below ``coverage_threshold`` (and fewer than
``max_unfold_steps`` unfolding decisions were made) the unfolding policy acts. Then the
keypoints are taken once, from the simulator (``privileged``) or a keypoint detector (its
pixels back-projected through the depth image and the camera model), the folder plans its
``fold_step`` actions from them, and they are returned one per decision. After the last one
the policy ends the episode (:class:`garmentfw.errors.StopEpisode`); so it does, unfolded, when
the folder misses a keypoint it needs (:class:`garmentfw.errors.MissingKeypointsError`: a
detector found it below its confidence), and the fold counts as failed. Every action's ``info``
names its ``phase`` (``unfold`` or ``fold``); fold steps also carry the ``keypoint_source`` and
the keypoints (world metres) they were planned from.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from garmentfw.camera import pixel_to_world_at_depth
from garmentfw.config import build, component_node
from garmentfw.errors import ConfigError, MissingKeypointsError, StopEpisode
from garmentfw.folding import DEFAULT_FOLDER
from garmentfw.metrics import observation_coverage
from garmentfw.policies.config import PRIVILEGED, UnfoldThenFoldConfig
from garmentfw.registry import ComponentKind
from garmentfw.types import GarmentCategory, Observation, PrimitiveAction

__all__ = ["UnfoldThenFold"]


class UnfoldThenFold:
    """The unfold-then-fold policy (:class:`garmentfw.core.Policy`)."""

    def __init__(self, config: UnfoldThenFoldConfig | None = None) -> None:
        self.config = config or UnfoldThenFoldConfig()
        self.category = GarmentCategory(self.config.category)
        if self.config.unfold is None:
            raise ConfigError("policy.unfold is not set: name the unfolding policy, e.g. "
                              "policy@policy.unfold=apsnet_cpu (the unfold_fold recipe does)")
        self.unfold = build(ComponentKind.POLICY, component_node(self.config.unfold, ""))
        self.folder = build(ComponentKind.FOLDER, component_node(self.config.folder, DEFAULT_FOLDER))
        keypoints = component_node(self.config.keypoints, PRIVILEGED)
        self.keypoint_source = str(keypoints.get("name", PRIVILEGED))
        self.detector = (None if self.keypoint_source == PRIVILEGED
                         else build(ComponentKind.KEYPOINT_DETECTOR, keypoints))
        self._queue: list[PrimitiveAction] | None = None
        self._unfold_steps = 0

    def reset(self, *, seed: int) -> None:
        """Start an episode: unfolding first."""
        self.unfold.reset(seed=seed)
        self._queue, self._unfold_steps = None, 0

    def keypoints_world(self, observation: Observation) -> dict[str, np.ndarray]:
        """The keypoints the folds are planned from, world metres."""
        if self.detector is None:
            if observation.state is None:
                raise ConfigError("keypoints=privileged needs a simulator with privileged state; "
                                  "configure a keypoint detector (policy.keypoints.name=deeplab)")
            return {k: np.asarray(v, np.float64) for k, v in observation.state.keypoints.items()}
        return {name: pixel_to_world_at_depth(observation.camera, pixel, observation.depth)
                for name, pixel in self.detector.detect(observation, self.category).items()}

    def act(self, observation: Observation) -> PrimitiveAction:
        """The unfolding policy's action, or the next fold step."""
        if self._queue is None:
            flat = observation_coverage(observation)
            unfolded = flat is not None and flat >= self.config.coverage_threshold
            if not unfolded and self._unfold_steps < self.config.max_unfold_steps:
                self._unfold_steps += 1
                action = self.unfold.act(observation)
                return dataclasses.replace(action, info={**action.info, "phase": "unfold"})
            keypoints = self.keypoints_world(observation)
            try:
                plan = self.folder.plan(observation, keypoints, self.category)
            except MissingKeypointsError as error:  # e.g. a keypoint below detection confidence
                raise StopEpisode(f"not folded: {error}") from None
            info = {"phase": "fold", "keypoint_source": self.keypoint_source,
                    "keypoints": {k: [float(x) for x in v] for k, v in keypoints.items()},
                    "coverage_at_fold": flat}
            self._queue = [dataclasses.replace(a, info={**a.info, **info}) for a in plan]
        if not self._queue:
            raise StopEpisode("folded: every fold step of the plan is done")
        return self._queue.pop(0)
