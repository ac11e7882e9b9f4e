"""Shared pieces of the primitives: arm assignment, reachability, frames, privileged sag.

The arms' geometry comes from the simulator's observation (:attr:`Observation.arms`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence

import numpy as np

from garmentfw.core import FrameCallback, Simulator
from garmentfw.errors import MalformedActionError, UnreachableError
from garmentfw.primitives.config import OnUnreachable
from garmentfw.primitives.protocols import PrivilegedGrasp, ReachabilityAware, TautnessSensor
from garmentfw.types import ArmBase, Frame, PrimitiveAction, PrimitiveResult

__all__ = [
    "FrameLog",
    "arm_bases",
    "assign_arms",
    "check_reach",
    "cloth_tension_n",
    "grasp",
    "privileged_sag_m",
    "unreachable_result",
]


class FrameLog:
    """Forwards frames to the caller's callback and keeps them when asked to."""

    def __init__(self, on_frame: FrameCallback | None, *, keep: bool) -> None:
        self._on_frame = on_frame
        self._keep = keep
        self.frames: list[Frame] = []
        self.started = time.perf_counter()

    def __call__(self, frame: Frame) -> None:
        if self._keep:
            self.frames.append(frame)
        if self._on_frame is not None:
            self._on_frame(frame)

    @property
    def wall_s(self) -> float:
        """Wall-clock seconds since the log was made."""
        return time.perf_counter() - self.started


def arm_bases(sim: Simulator) -> tuple[ArmBase, ...]:
    """The simulator's arms (:meth:`Simulator.arm_bases`, what its observations report)."""
    return tuple(arm for arm in sim.arm_bases() if arm.name in sim.arms)


def assign_arms(sim: Simulator, action: PrimitiveAction, *,
                bases: Sequence[ArmBase] | None = None) -> tuple[str, ...]:
    """The arm of each grasp: the action's own, else chosen by the arms' bases.

    Two grasps: the one with the smaller x goes to the arm whose base has the smaller x
    (``left``). One grasp: the arm whose base is nearest. ``bases`` default to those the
    simulator's observation reports (:func:`arm_bases`).

    Raises:
        MalformedActionError: Arms the simulator does not have, one arm for two grasps, or not
            one or two grasps.

    """
    from garmentfw.spatial import fling_arms, nearest_arm  # spatial loads OpenCV: on use

    picks = action.picks_world
    if action.arms:
        unknown = [a for a in action.arms if a not in sim.arms]
        if unknown:
            raise MalformedActionError(f"unknown arms {unknown}; this simulator has {sim.arms}")
        if len(set(action.arms)) != len(action.arms):
            raise MalformedActionError(f"one arm assigned to two grasps: {action.arms}")
        return tuple(action.arms)
    if len(picks) not in (1, 2):
        raise MalformedActionError(
            f"{len(picks)} grasps; a primitive takes one or two (this simulator has "
            f"{len(sim.arms)} arms)")
    bases = arm_bases(sim) if bases is None else bases
    if len(picks) == 1:
        return (nearest_arm(picks[0], bases),)
    low, high = fling_arms(bases)
    return (low, high) if picks[0, 0] <= picks[1, 0] else (high, low)


def check_reach(sim: Simulator, paths: Mapping[str, np.ndarray], mode: OnUnreachable,
                what: str) -> bool:
    """True when every arm can follow its path, or when the simulator cannot tell.

    Raises:
        UnreachableError: In ``error`` mode, naming the arms that cannot.

    """
    if not isinstance(sim, ReachabilityAware):
        return True
    answer = sim.reachable({arm: np.asarray(p, float) for arm, p in paths.items()})
    failing = sorted(arm for arm, ok in answer.items() if not ok)
    if not failing:
        return True
    if mode == OnUnreachable.ERROR:
        raise UnreachableError(
            f"{what}: the {' and '.join(failing)} arm(s) cannot follow the path within their "
            f"joint limits; pick points inside the reachability map or set on_unreachable=flag"
        )
    return False


def abandoned_result(sim: Simulator, arms: Sequence[str], log: FrameLog, error: UnreachableError,
                     mode: OnUnreachable, *, settle_s: float) -> PrimitiveResult:
    """The result of a move the simulator refused half-way (``flag``: let go, settle, flagged).

    In ``error`` mode the error is raised again.
    """
    if mode is not OnUnreachable.FLAG:
        raise error
    sim.release(tuple(arms))
    sim.settle(max_time_s=settle_s, on_frame=log)
    return unreachable_result(sim, log, f"a move on the way: {error}")


def unreachable_result(sim: Simulator, log: FrameLog, why: str) -> PrimitiveResult:
    """The unchanged observation, flagged unreachable."""
    return PrimitiveResult(observation=sim.observe(), frames=tuple(log.frames), reachable=False,
                           info={"unreachable": why, "wall_s": log.wall_s})


def privileged_sag_m(positions: np.ndarray, a: np.ndarray, b: np.ndarray, *, bins: int = 8,
                     band_m: float = 0.08) -> float:
    """Sag of the cloth's top edge between two grippers, from particle positions (metres).

    The segment between the grippers is cut into ``bins`` pieces (the outer tenth at each end
    left out); in each, the highest particle within ``band_m`` of the vertical plane through the
    grippers gives the top edge. The sag is the gripper height minus the lowest of those edge
    heights; a piece with no particle at all returns inf (the cloth does not span the gap).
    """
    pos = np.asarray(positions, dtype=np.float64)
    a, b = np.asarray(a, float), np.asarray(b, float)
    axis = b[:2] - a[:2]
    length = float(np.linalg.norm(axis))
    if length < 1e-6:
        return 0.0
    axis /= length
    rel = pos[:, :2] - a[:2]
    t = rel @ axis / length
    lateral = np.abs(rel @ np.array([-axis[1], axis[0]]))
    use = (t > 0.1) & (t < 0.9) & (lateral < band_m)
    if not use.any():
        return float("inf")
    which = np.minimum(((t[use] - 0.1) / 0.8 * bins).astype(int), bins - 1)
    tops = np.full(bins, -np.inf)
    np.maximum.at(tops, which, pos[use, 2])
    if not np.isfinite(tops).all():
        return float("inf")
    return float(0.5 * (a[2] + b[2]) - tops.min())


def grasp(sim: Simulator, action: PrimitiveAction, arms: Sequence[str],
          points: Mapping[str, np.ndarray]) -> Mapping[str, int]:
    """Close the grippers on ``points`` (arm -> world point, metres).

    ``arms[i]`` holds grasp ``i`` of the action (:func:`assign_arms`). An action that names
    ``grasp_keypoints``, on a simulator that can, grasps those keypoints' own particles instead.
    """
    if action.grasp_keypoints and isinstance(sim, PrivilegedGrasp):
        return sim.grasp_keypoints(dict(zip(arms, action.grasp_keypoints, strict=True)))
    return sim.grasp(points)


def cloth_tension_n(sim: Simulator, arms: Sequence[str], axis: np.ndarray
                    ) -> tuple[float, float] | None:
    """(tension, load) between two grippers from the simulator's force sensors, newtons.

    The tension is the mean over the two grippers of the cloth force's component towards the
    other gripper, along ``axis`` (a unit vector from the first arm's gripper to the second's);
    the load is the mean downward force. None when the simulator has no force sensors.
    """
    if not isinstance(sim, TautnessSensor):
        return None
    left, right = arms
    forces = sim.gripper_forces_n((left, right))
    tension = 0.5 * (float(forces[left] @ axis) - float(forces[right] @ axis))
    load = -0.5 * (float(forces[left][2]) + float(forces[right][2]))
    return tension, load
