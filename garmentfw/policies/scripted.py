"""``scripted``: an expert that reads privileged keypoints (a reference, not a learner).

It flings at the shoulders (``flings`` times, again while coverage is low), then picks the
keypoint farthest from its target and places it onto the target. Being privileged, it flings
by keypoint (``PrimitiveAction.grasp_keypoints``): a simulator that can
(:class:`garmentfw.primitives.PrivilegedGrasp`) holds the shoulders' own particles even where
they lie buried in a pile, which a real gripper coming down from above could not reach. Its
pick-and-place grasps as a real gripper does, the top-most cloth at the keypoint (a buried
sleeve end held by its own particles would drag the garment lying over it along).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.errors import GarmentfwError
from garmentfw.metrics import common_keypoints, coverage
from garmentfw.policies.config import ScriptedPolicyConfig
from garmentfw.spatial import fling_arms, nearest_arm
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
        self._recentres = 0

    def reset(self, *, seed: int) -> None:
        """Start an episode (the policy is deterministic; ``seed`` is unused)."""
        self._flings = 0
        self._recentres = 0

    def _out_of_reach(self, observation: Observation, picks: np.ndarray,
                      arms: tuple[str, ...]) -> bool:
        """True when an arm cannot reach its grasp: by its reach map, else by its reach disc."""
        maps = observation.reach_maps
        bases = {arm.name: arm for arm in observation.arms}
        h, w = observation.mask.shape
        pixels = np.round(world_to_pixel(observation.camera, picks))
        for (row, col), point, arm in zip(pixels, picks, arms, strict=True):
            if arm in maps:
                inside = 0 <= row < h and 0 <= col < w
                if not inside or not maps[arm][int(row), int(col)]:
                    return True
            elif arm in bases and bases[arm].distance_xy_m(point) > bases[arm].reach_m:
                return True
        return False

    def _recentre(self, observation: Observation, particles: np.ndarray,
                  point_xy: np.ndarray | None = None) -> PrimitiveAction:
        """Drag the garment so that ``point_xy`` (metres) moves to the table centre.

        The pick is the particle nearest that point (the garment's centroid by default).
        """
        centre = particles[:, :2].mean(axis=0) if point_xy is None else np.asarray(point_xy)[:2]
        pick = particles[int(np.argmin(np.linalg.norm(particles[:, :2] - centre, axis=1)))]
        place = pick.copy()
        place[:2] -= centre
        place[2] = self.config.lift_place_m
        pick, place = pick[None].astype(np.float64), place[None].astype(np.float64)
        camera = observation.camera
        return PrimitiveAction(
            kind=PrimitiveKind.PICK_PLACE, picks_world=pick, places_world=place,
            picks_pixel=world_to_pixel(camera, pick), places_pixel=world_to_pixel(camera, place),
            arms=(nearest_arm(pick[0], observation.arms),),
            info={"policy": "scripted", "recentre": True},
        )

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
        particles = state.particle_positions
        if self._wants_fling(observation):
            fling = self._fling_or_recentre(observation, keypoints, particles)
            if fling is not None:
                return fling
        place = self._place_worst(observation, keypoints)
        if place is None and self._flings < self.config.max_flings:
            # no keypoint on top within reach: shake the garment out again instead
            fling = self._fling_or_recentre(observation, keypoints, particles)
            if fling is not None:
                return fling
        if place is None:
            place = self._fallback(observation, keypoints, particles)
        return place

    def _fling_or_recentre(self, observation: Observation, keypoints: Mapping[str, np.ndarray],
                           particles: np.ndarray) -> PrimitiveAction | None:
        """A fling by the fling keypoints, or the recentring drag it needs first.

        None when the fling is out of reach and no recentring is left (it counts as done).
        """
        a, b = fling_pair(keypoints, self.config.fling_keypoints)
        picks = np.stack([keypoints[a], keypoints[b]])
        if picks[0, 0] > picks[1, 0]:  # the arm whose base has the smaller x takes the smaller x
            picks, (a, b) = picks[::-1].copy(), (b, a)
        unreachable = self._out_of_reach(observation, picks, fling_arms(observation.arms))
        if unreachable and self._recentres < self.config.max_recentres:
            self._recentres += 1  # fling once the grasp points are nearer the centre
            return self._recentre(observation, particles, picks.mean(axis=0))
        self._flings += 1  # an unreachable fling is skipped, not issued
        return None if unreachable else self._fling(observation, picks, (a, b))

    def _fling(self, observation: Observation, picks: np.ndarray, names: tuple[str, str]
               ) -> PrimitiveAction:
        return PrimitiveAction(
            kind=PrimitiveKind.FLING,
            picks_world=picks,
            picks_pixel=world_to_pixel(observation.camera, picks),
            arms=fling_arms(observation.arms),
            grasp_keypoints=names,
            info={"policy": "scripted", "keypoints": list(names)},
        )

    def _place_worst(self, observation: Observation, keypoints: Mapping[str, np.ndarray]
                     ) -> PrimitiveAction | None:
        """Pick-and-place the worst keypoint onto its target, or None when there is none to take.

        The keypoint farthest from its target among those on top of the cloth whose pick and
        place one arm reaches.
        """
        target = observation.target
        assert target is not None and observation.state is not None
        particles = observation.state.particle_positions
        errors = self._errors(observation, keypoints)
        for name in sorted(errors, key=lambda n: -errors[n]):
            if not _on_top(keypoints[name], particles, self.config.buried_m):
                continue  # a gripper would lift the cloth lying over it
            pick, place = self._pick_place_points(observation, keypoints, name)
            arm = self._arm_for(observation, pick, place)
            if arm is not None:
                return self._pick_place(observation, name, pick, place, arm, errors[name])
        return None

    def _fallback(self, observation: Observation, keypoints: Mapping[str, np.ndarray],
                  particles: np.ndarray) -> PrimitiveAction:
        """Recentre while allowed, else place the worst keypoint with the nearer arm anyway."""
        if self._recentres < self.config.max_recentres:
            self._recentres += 1
            return self._recentre(observation, particles)
        errors = self._errors(observation, keypoints)
        name = max(errors, key=lambda n: errors[n])
        pick, place = self._pick_place_points(observation, keypoints, name)
        arm = nearest_arm(pick[0], observation.arms)
        return self._pick_place(observation, name, pick, place, arm, errors[name])

    @staticmethod
    def _errors(observation: Observation, keypoints: Mapping[str, np.ndarray]) -> dict[str, float]:
        """Keypoint name -> distance from its target, metres."""
        assert observation.target is not None
        goal = observation.target.keypoints_world
        return {n: float(np.linalg.norm(keypoints[n] - goal[n]))
                for n in common_keypoints(keypoints, goal)}

    def _pick_place_points(self, observation: Observation, keypoints: Mapping[str, np.ndarray],
                           name: str) -> tuple[np.ndarray, np.ndarray]:
        assert observation.target is not None
        place = np.asarray(observation.target.keypoints_world[name], np.float64)[None].copy()
        place[:, 2] += self.config.lift_place_m
        return keypoints[name][None], place

    @staticmethod
    def _pick_place(observation: Observation, name: str, pick: np.ndarray, place: np.ndarray,
                    arm: str, error_m: float) -> PrimitiveAction:
        camera = observation.camera
        return PrimitiveAction(
            kind=PrimitiveKind.PICK_PLACE,
            picks_world=pick,
            places_world=place,
            picks_pixel=world_to_pixel(camera, pick),
            places_pixel=world_to_pixel(camera, place),
            arms=(arm,),
            info={"policy": "scripted", "keypoint": name, "error_m": error_m},
        )

    def _arm_for(self, observation: Observation, pick: np.ndarray, place: np.ndarray) -> str | None:
        """The arm (nearest first) that reaches both points, per the reach maps (if any)."""
        points = np.concatenate([pick, place])
        for arm in sorted(observation.arms, key=lambda arm: arm.distance_xy_m(pick[0])):
            if not self._out_of_reach(observation, points, (arm.name, arm.name)):
                return arm.name
        return None


def _on_top(point: np.ndarray, particles: np.ndarray, buried_m: float) -> bool:
    """Whether ``point`` lies within ``buried_m`` (metres) of the cloth's top surface above it.

    The surface height is that of the highest particle within 2 cm of the vertical through it.
    """
    near = np.linalg.norm(particles[:, :2] - point[:2], axis=1) <= 0.02
    return not near.any() or float(particles[near, 2].max()) - float(point[2]) <= buried_m
