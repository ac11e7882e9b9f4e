"""``scripted``: an expert that reads privileged keypoints (a reference, not a learner).

It flings at the shoulders (``flings`` times, again while coverage is low), then picks the
keypoint farthest from its target and places it onto the target.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.errors import GarmentfwError
from garmentfw.metrics.image import coverage
from garmentfw.metrics.keypoints import common_keypoints
from garmentfw.policies.config import ScriptedPolicyConfig
from garmentfw.spatial.actions import nearest_arm
from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind

__all__ = ["PolicyInputError", "ScriptedPolicy", "fling_pair"]

_FALLBACK_PAIRS = (("left_waist", "right_waist"), ("top_left", "top_right"))


class PolicyInputError(GarmentfwError):
    """The policy needs an input the observation lacks (privileged keypoints, a target)."""


def fling_pair(keypoints: Mapping[str, np.ndarray], preferred: tuple[str, str]) -> tuple[str, str]:
    """Choose the two keypoints to fling by.

    ``preferred`` when both exist, else the waist, else the top corners, else the two keypoints
    farthest apart (in name order).
    """
    for pair in (tuple(preferred), *_FALLBACK_PAIRS):
        if len(pair) == 2 and all(n in keypoints for n in pair):
            return pair[0], pair[1]
    names = sorted(keypoints)
    if len(names) < 2:
        raise PolicyInputError(f"a fling needs two keypoints, the state has {names}")
    pairs = itertools.combinations(names, 2)
    a, b = max(pairs, key=lambda p: float(np.linalg.norm(keypoints[p[0]] - keypoints[p[1]])))
    return a, b


class ScriptedPolicy:
    """Fling at the shoulders, then pick-and-place the worst keypoint onto its target."""

    def __init__(self, config: ScriptedPolicyConfig | None = None) -> None:
        self.config = config or ScriptedPolicyConfig()
        self._flings = 0

    def reset(self, *, seed: int) -> None:
        """Start an episode (the policy is deterministic; ``seed`` is unused)."""
        self._flings = 0

    def _wants_fling(self, observation: Observation) -> bool:
        c = self.config
        if self._flings < c.flings:
            return True
        if self._flings >= c.max_flings or c.refling_below_coverage <= 0:
            return False
        target = observation.target
        assert target is not None
        return (
            coverage(observation.mask, observation.camera, target.flat_area_m2)
            < c.refling_below_coverage
        )

    def act(self, observation: Observation) -> PrimitiveAction:
        """The next scripted action."""
        state, target = observation.state, observation.target
        if state is None or not state.keypoints or target is None:
            raise PolicyInputError(
                "the scripted policy needs privileged keypoints (observation.state) and the target "
                "(observation.target); use it in simulation only"
            )
        keypoints = {n: np.asarray(p, np.float64) for n, p in state.keypoints.items()}
        camera = observation.camera
        if self._wants_fling(observation):
            self._flings += 1
            a, b = fling_pair(keypoints, self.config.fling_keypoints)
            picks = np.stack([keypoints[a], keypoints[b]])
            if picks[0, 0] > picks[1, 0]:  # the left arm (base at -x) takes the smaller x
                picks, (a, b) = picks[::-1].copy(), (b, a)
            return PrimitiveAction(
                kind=PrimitiveKind.FLING,
                picks_world=picks,
                picks_pixel=world_to_pixel(camera, picks),
                arms=("left", "right"),
                info={"policy": "scripted", "keypoints": [a, b]},
            )
        names = common_keypoints(keypoints, target.keypoints_world)
        errors = [float(np.linalg.norm(keypoints[n] - target.keypoints_world[n])) for n in names]
        worst = names[int(np.argmax(errors))]
        pick = keypoints[worst][None]
        place = np.asarray(target.keypoints_world[worst], np.float64)[None].copy()
        place[:, 2] += self.config.lift_place_m
        return PrimitiveAction(
            kind=PrimitiveKind.PICK_PLACE,
            picks_world=pick,
            places_world=place,
            picks_pixel=world_to_pixel(camera, pick),
            places_pixel=world_to_pixel(camera, place),
            arms=(nearest_arm(pick[0]),),
            info={"policy": "scripted", "keypoint": worst, "error_m": max(errors)},
        )
