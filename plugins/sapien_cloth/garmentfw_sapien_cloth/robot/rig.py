"""The robots that move the pickers: two UR5 arms with IK, or two free pickers.

A :class:`Rig` owns where each picker is and what drives it: it plans a picker path (dense
samples, the joints along them, whether each is reached), parks, reports joints and link poses,
and each arm's reach at a height. The simulator drives the cloth and asks its rig for the rest.

- :class:`UR5Rig` (``sim.rig=ur5``, the default): kinematic UR5s; a path is reached when IK
  converges within joint limits at every sample.
- :class:`PickerRig` (``sim.rig=pickers``): free spherical pickers as in the paper's simulation
  (its Appendix C, SoftGym's pickers): no joints, every path reached. The arm bases and reach
  it reports are the UR5 rig's, so the spatial action masks are the same on both rigs.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from garmentfw.timing import span
from garmentfw_sapien_cloth.config import RigKind
from garmentfw_sapien_cloth.robot.kinematics import PARK_Q, ArmKinematics

__all__ = ["PICKER_FRAME", "Path", "PickerRig", "Rig", "RigKind", "UR5Rig", "make_rig"]

PICKER_FRAME = "picker"
"""Link name of a free picker in :meth:`Rig.link_poses` (``<arm>/picker``)."""


@dataclass(frozen=True)
class Path:
    """A planned picker path."""

    points_m: np.ndarray
    """(K, 3) picker positions along the path, metres (sampled every ``path_step_m``)."""
    joints: np.ndarray
    """(K, J) joint angles at each sample, radians (J = 0 for a free picker)."""
    ok: np.ndarray
    """(K,) bool: the picker reaches each sample."""

    @property
    def reached(self) -> bool:
        """Every sample is reached."""
        return bool(self.ok.all())


class Rig(Protocol):
    """The robots of a simulator: picker positions, paths, joints and reach."""

    kind: RigKind
    arms: tuple[str, ...]

    def park(self) -> None:
        """Put every picker at its parking position (every joint at rest)."""
        ...

    def plan(self, arm: str, points_m: np.ndarray) -> Path:
        """The path of ``arm``'s picker along the polyline ``points_m`` (K, 3) metres."""
        ...

    def put(self, arm: str, tip_m: np.ndarray, joints: np.ndarray) -> None:
        """Record that ``arm``'s picker is at ``tip_m`` (3,) with ``joints`` (a row of a :class:`Path`)."""
        ...

    def tips(self) -> dict[str, np.ndarray]:
        """Arm name -> picker position, metres."""
        ...

    def joint_positions(self) -> dict[str, np.ndarray]:
        """Arm name -> joint angles, radians (empty for free pickers)."""
        ...

    def link_poses(self) -> dict[str, np.ndarray]:
        """``<arm>/<link>`` -> 4x4 world pose, metres."""
        ...

    def reach_interval(self, arm: str, height_m: float) -> tuple[float, float]:
        """(min, max) horizontal distance from ``arm``'s base its picker reaches at ``height_m``, metres."""
        ...


def _dense(points: np.ndarray, step_m: float) -> np.ndarray:
    """The polyline ``points`` (K, 3) sampled at most ``step_m`` apart (its first point first)."""
    samples = [points[:1]]
    for a, b in itertools.pairwise(points):
        count = max(1, math.ceil(float(np.linalg.norm(b - a)) / step_m))
        samples.append(a + (b - a) * (np.arange(1, count + 1)[:, None] / count))
    return np.concatenate(samples)


class UR5Rig:
    """Two kinematic UR5s: each path solved by IK from the arm's current joints.

    Args:
        kinematics: Arm name -> its UR5's kinematics (base pose, tool, tolerances).
        path_step_m: Spacing of the IK samples along a path, metres.

    """

    kind = RigKind.UR5

    def __init__(self, kinematics: Mapping[str, ArmKinematics], *, path_step_m: float) -> None:
        self.kinematics = dict(kinematics)
        self.arms = tuple(self.kinematics)
        self.path_step_m = path_step_m
        self._park_tips = {arm: k.tip_pose(PARK_Q)[0] for arm, k in self.kinematics.items()}
        self._reach: dict[tuple[str, float], tuple[float, float]] = {}
        self._joints: dict[str, np.ndarray] = {}
        self._tips: dict[str, np.ndarray] = {}
        self.park()

    def park(self) -> None:
        """Every arm at :data:`PARK_Q`, its picker at the parked tip."""
        self._joints = {arm: PARK_Q.copy() for arm in self.arms}
        self._tips = dict(self._park_tips)

    def plan(self, arm: str, points_m: np.ndarray) -> Path:
        """IK along the polyline sampled every ``path_step_m``, warm-started from the arm's joints."""
        dense = _dense(np.asarray(points_m, float), self.path_step_m)
        with span("ik"):
            q, ok = self.kinematics[arm].solve_path(dense, self._joints[arm])
        return Path(points_m=dense, joints=q, ok=ok)

    def put(self, arm: str, tip_m: np.ndarray, joints: np.ndarray) -> None:
        """Set ``arm``'s picker position and joints."""
        self._tips[arm] = tip_m
        self._joints[arm] = joints

    def tips(self) -> dict[str, np.ndarray]:
        """Arm name -> picker tip position, metres."""
        return {arm: p.copy() for arm, p in self._tips.items()}

    def joint_positions(self) -> dict[str, np.ndarray]:
        """Arm name -> six joint angles, radians."""
        return {arm: q.copy() for arm, q in self._joints.items()}

    def link_poses(self) -> dict[str, np.ndarray]:
        """``<arm>/<joint frame>`` -> 4x4 world pose of every arm link frame, metres."""
        return {f"{arm}/{name}": pose for arm in self.arms
                for name, pose in self.kinematics[arm].link_poses(self._joints[arm]).items()}

    def reach_interval(self, arm: str, height_m: float) -> tuple[float, float]:
        """The UR5's reach at ``height_m`` (IK sweep, computed once per arm and height)."""
        key = (arm, round(float(height_m), 3))
        if key not in self._reach:
            self._reach[key] = self.kinematics[arm].reach_interval(float(height_m))
        return self._reach[key]


class PickerRig:
    """Two free pickers: no joints, no limits; every path is reached.

    The reach it reports (for the spatial action masks) is the UR5 rig's, from ``workspace``,
    so a policy sees the same masks on both rigs; the pickers themselves go anywhere.

    Args:
        workspace: The UR5 rig whose bases and reach the masks keep (its arms are not moved).

    """

    kind = RigKind.PICKERS

    def __init__(self, workspace: UR5Rig) -> None:
        self.workspace = workspace
        self.arms = workspace.arms
        self.path_step_m = workspace.path_step_m
        self._park_tips = workspace.tips()
        self._tips: dict[str, np.ndarray] = {}
        self.park()

    def park(self) -> None:
        """Every picker where the UR5 rig parks its tip."""
        self._tips = {arm: p.copy() for arm, p in self._park_tips.items()}

    def plan(self, arm: str, points_m: np.ndarray) -> Path:
        """The polyline sampled every ``path_step_m``; every sample reached."""
        dense = _dense(np.asarray(points_m, float), self.path_step_m)
        return Path(points_m=dense, joints=np.zeros((len(dense), 0)), ok=np.ones(len(dense), bool))

    def put(self, arm: str, tip_m: np.ndarray, joints: np.ndarray) -> None:
        """Set ``arm``'s picker position (a free picker has no joints)."""
        self._tips[arm] = tip_m

    def tips(self) -> dict[str, np.ndarray]:
        """Arm name -> picker position, metres."""
        return {arm: p.copy() for arm, p in self._tips.items()}

    def joint_positions(self) -> dict[str, np.ndarray]:
        """Free pickers have no joints: empty."""
        return {}

    def link_poses(self) -> dict[str, np.ndarray]:
        """``<arm>/picker`` -> 4x4 world pose (identity rotation at the picker), metres."""
        poses = {}
        for arm, tip in self._tips.items():
            pose = np.eye(4)
            pose[:3, 3] = tip
            poses[f"{arm}/{PICKER_FRAME}"] = pose
        return poses

    def reach_interval(self, arm: str, height_m: float) -> tuple[float, float]:
        """The UR5 rig's reach (what the masks use; the picker itself is not limited)."""
        return self.workspace.reach_interval(arm, height_m)


def make_rig(kind: RigKind | str, kinematics: Mapping[str, ArmKinematics], *,
             path_step_m: float) -> UR5Rig | PickerRig:
    """The rig of ``kind`` over the arms of ``kinematics``."""
    ur5 = UR5Rig(kinematics, path_step_m=path_step_m)
    return ur5 if RigKind(kind) is RigKind.UR5 else PickerRig(ur5)
