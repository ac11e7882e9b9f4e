"""Unfold, then fold: a policy that hands over from an unfolding policy to a folder.

Each decision, while the garment's coverage is below ``coverage_threshold`` (and fewer than
``max_unfold_steps`` unfolding decisions were made) the unfolding policy acts. A garment still
below the threshold after them ends its episode unfolded (unless ``fold_below_threshold``).
Then it folds, one ``fold_step`` per decision. Closed loop (``closed_loop`` and a
:class:`garmentfw.core.StepwiseFolder`): before every step the keypoints are taken again, from
the simulator (``privileged``) or a keypoint detector (its pixels back-projected through the
depth image and the camera model), checked against the garment's own layout
(:func:`garmentfw.folding.checks.implausible`), and the step is planned from them. Open loop:
the keypoints once, the whole plan from them. After the last step the policy ends the episode
(:class:`garmentfw.errors.StopEpisode`); so it does, with the reason, when a keypoint is
implausible or missing (:class:`garmentfw.errors.MissingKeypointsError`: a detector found it
below its confidence), and the fold counts as failed. Every action's ``info`` names its
``phase`` (``unfold`` or ``fold``); fold steps also carry the ``keypoint_source``, the
keypoints (world metres) they were planned from and the coverage at the hand-over.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from garmentfw.camera import pixel_to_world_at_depth
from garmentfw.config import build, component_node
from garmentfw.core import StepwiseFolder
from garmentfw.errors import ConfigError, MissingKeypointsError, StopEpisode
from garmentfw.folding import DEFAULT_FOLDER
from garmentfw.folding.checks import implausible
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
        self.stepwise = self.config.closed_loop and isinstance(self.folder, StepwiseFolder)
        self._queue: list[PrimitiveAction] | None = None
        self._done: list[PrimitiveAction] = []
        self._unfold_steps = 0
        self._handover: float | None = None

    def reset(self, *, seed: int) -> None:
        """Start an episode: unfolding first."""
        self.unfold.reset(seed=seed)
        self._queue, self._done, self._unfold_steps, self._handover = None, [], 0, None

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
        if self._queue is None and not self._done:
            flat = observation_coverage(observation)
            unfolded = flat is not None and flat >= self.config.coverage_threshold
            if not unfolded and self._unfold_steps < self.config.max_unfold_steps:
                self._unfold_steps += 1
                action = self.unfold.act(observation)
                return dataclasses.replace(action, info={**action.info, "phase": "unfold"})
            if not unfolded and not self.config.fold_below_threshold and flat is not None:
                raise StopEpisode(f"not folded: coverage {flat:.3f} below {self.config.coverage_threshold} "
                                  f"after {self._unfold_steps} unfolding decisions")
            self._handover = flat
            if not self.stepwise:
                self._queue = self._open_loop(observation)
        if not self.stepwise:
            if not self._queue:
                raise StopEpisode("folded: every fold step of the plan is done")
            return self._queue.pop(0)
        return self._next_step(observation)

    def _info(self, keypoints: dict[str, np.ndarray]) -> dict[str, object]:
        return {"phase": "fold", "keypoint_source": self.keypoint_source,
                "keypoints": {k: [float(x) for x in v] for k, v in keypoints.items()},
                "coverage_at_fold": self._handover}

    def _open_loop(self, observation: Observation) -> list[PrimitiveAction]:
        keypoints = self.keypoints_world(observation)
        try:
            plan = self.folder.plan(observation, keypoints, self.category)
        except MissingKeypointsError as error:  # e.g. a keypoint below detection confidence
            raise StopEpisode(f"not folded: {error}") from None
        return [dataclasses.replace(a, info={**a.info, **self._info(keypoints)}) for a in plan]

    def _next_step(self, observation: Observation) -> PrimitiveAction:
        assert isinstance(self.folder, StepwiseFolder)
        keypoints = self.keypoints_world(observation)
        done = len(self._done)
        names = self.folder.step_keypoints(self.category, done)
        if observation.target is not None:
            reason = implausible(keypoints, observation.target.keypoints_world, names,
                                 tolerance=self.config.plausibility_tolerance)
            if reason:
                raise StopEpisode(f"not folded: before fold step {done + 1}: {reason}")
        try:
            step = self.folder.plan_step(observation, keypoints, self.category, tuple(self._done))
        except MissingKeypointsError as error:
            raise StopEpisode(f"not folded: {error}") from None
        if step is None:
            raise StopEpisode("folded: every fold step of the plan is done")
        self._done.append(step)
        return dataclasses.replace(step, info={**step.info, **self._info(keypoints)})
