"""Pinocchio kinematics of one UR5 arm with a downward-pointing picker.

The picker tip sits ``tool_length_m`` along the flange axis (``tool0`` z). IK is a damped
least-squares CLIK on the tip position (3) and, for targets below ``down_below_m`` (grasping
and placing near the table), the tool axis pointing straight down (2); the rotation about the
tool axis is left free, and high waypoints (lifting, flinging) leave the tool orientation free. Joint limits come from the joint-limited UR5 URDF
(every joint within +-pi), so what an arm can reach depends only on the horizontal distance from
its base and the height: :meth:`ArmKinematics.reach_interval` exploits that symmetry to build
reachability maps cheaply.
"""

from __future__ import annotations

import functools
import importlib.metadata
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from garmentfw.errors import GarmentfwError

__all__ = ["ArmKinematics", "IKResult", "ur5_package_dir", "ur5_urdf_path"]

_URDF = "robots/ur_description/urdf/ur5_joint_limited_robot.urdf"
_DOWN = np.array([0.0, 0.0, -1.0])
_EYE3 = np.eye(3)
_NO_ROTATION = np.zeros(3)
READY_Q = np.array([0.0, -1.9, 1.9, -1.57, -1.57, 0.0])
"""A seed configuration: elbow up, tool pointing down, tip about 0.5 m in front of the base."""
PARK_Q = np.array([0.0, -2.9, 2.6, -1.3, -1.57, 0.0])
"""The parked configuration: folded back over the base, outside the observation camera's view."""


@functools.cache
def ur5_package_dir() -> Path:
    """The folder that ``package://`` mesh paths of the UR5 URDF are relative to."""
    share = Path(str(importlib.metadata.distribution("example-robot-data").locate_file(
        "cmeel.prefix/share")))
    if not (share / "example-robot-data" / _URDF).is_file():
        raise GarmentfwError(
            "the UR5 URDF of example-robot-data was not found; install example-robot-data==6.0.0"
        )
    return share


def ur5_urdf_path() -> Path:
    """Path of the joint-limited UR5 URDF shipped by example-robot-data."""
    return ur5_package_dir() / "example-robot-data" / _URDF


@dataclass(frozen=True, eq=False)
class IKResult:
    """A solved configuration and how well it meets its target."""

    q: np.ndarray
    """(6,) joint angles, radians."""
    position_error_m: float
    """Distance from the tip to the target, metres."""
    axis_error_rad: float
    """Angle between the tool axis and straight down, radians."""
    ok: bool
    """True when both errors are within tolerance."""


@functools.cache
def _model() -> pin.Model:
    return pin.buildModelFromUrdf(str(ur5_urdf_path()))


class ArmKinematics:
    """FK/IK of one UR5 whose base sits at ``base_xyz`` facing the table centre.

    Args:
        base_xyz: Base position in the world, metres.
        yaw_rad: Base rotation about world z, radians.
        tool_length_m: Flange-to-tip distance, metres.
        tolerance_m: Position tolerance of a successful IK, metres.
        axis_tolerance_rad: Tool-axis tolerance of a successful IK, radians.
        down_below_m: Targets lower than this (world z, metres) require the tool pointing down.

    """

    def __init__(
        self,
        base_xyz: tuple[float, float, float],
        yaw_rad: float,
        *,
        tool_length_m: float = 0.16,
        tolerance_m: float = 0.005,
        axis_tolerance_rad: float = 0.1,
        down_below_m: float = 0.2,
    ) -> None:
        self.model = _model()
        self.data = self.model.createData()
        self.tool_frame = self.model.getFrameId("tool0")
        self.base = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, yaw_rad), np.asarray(base_xyz, float))
        self.base_inv = self.base.inverse()
        self.tool_length_m = tool_length_m
        self.tolerance_m = tolerance_m
        self.axis_tolerance_rad = axis_tolerance_rad
        self.down_below_m = down_below_m
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The six actuated joint names."""
        return tuple(self.model.names[1:])

    def tip_pose(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World position (3,) of the picker tip and world direction (3,) of the tool axis."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        placement = self.base * self.data.oMf[self.tool_frame]
        axis = placement.rotation[:, 2]
        return placement.translation + self.tool_length_m * axis, axis

    def link_positions(self, q: np.ndarray) -> np.ndarray:
        """World positions (7, 3) of the base, each joint and the tip (for occlusion checks)."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q, float))
        joints = [(self.base * self.data.oMi[i]).translation for i in range(1, self.model.njoints)]
        tip, _ = self.tip_pose(q)
        return np.array([self.base.translation, *joints, tip])

    def link_poses(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """Joint frame name -> 4x4 world pose (metres) of each of the six joints, then the tool."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        poses = {self.model.names[i]: (self.base * self.data.oMi[i]).homogeneous
                 for i in range(1, self.model.njoints)}
        poses["tool0"] = (self.base * self.data.oMf[self.tool_frame]).homogeneous
        return poses

    def solve(self, target_m: np.ndarray, q0: np.ndarray | None = None, *,
              iterations: int = 60, damping: float = 1e-3) -> IKResult:
        """Damped least-squares IK for the tip at ``target_m`` (world, metres).

        The tool must point down when the target is lower than ``down_below_m``.
        """
        orient = float(target_m[2]) < self.down_below_m
        target_local = self.base_inv.act(np.asarray(target_m, float))
        q = np.array(self.seed(target_local) if q0 is None else q0, dtype=float)
        down_local = self.base_inv.rotation @ _DOWN
        model, data, frame = self.model, self.data, self.tool_frame
        close2 = (0.2 * self.tolerance_m) ** 2
        regularizer = damping * np.eye(6 if orient else 3)
        for _ in range(iterations):
            pin.computeJointJacobians(model, data, q)
            pin.updateFramePlacements(model, data)
            placement = data.oMf[frame]
            axis = placement.rotation[:, 2]
            tip = placement.translation + self.tool_length_m * axis
            e_pos = target_local - tip
            e_rot = _cross(axis, down_local) if orient else _NO_ROTATION
            if e_pos @ e_pos < close2 and e_rot @ e_rot < 1e-6:
                break
            jac = pin.getFrameJacobian(model, data, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            j_ang = jac[3:]
            j = jac[:3] - _skew(self.tool_length_m * axis) @ j_ang
            e = e_pos
            if orient:
                projector = _EYE3 - np.outer(axis, axis)
                j = np.vstack([j, projector @ j_ang])
                e = np.concatenate([e_pos, e_rot])
            dq = j.T @ np.linalg.solve(j @ j.T + regularizer, e)
            q = np.clip(q + dq, self.lower, self.upper)
        tip, axis = self.tip_pose(q)
        position_error = float(np.linalg.norm(tip - np.asarray(target_m, float)))
        axis_error = math.acos(float(np.clip(-axis[2], -1.0, 1.0)))
        ok = position_error <= self.tolerance_m and (
            not orient or axis_error <= self.axis_tolerance_rad)
        return IKResult(q=q, position_error_m=position_error, axis_error_rad=axis_error, ok=ok)

    def seed(self, target_local: np.ndarray) -> np.ndarray:
        """The ready pose with the base turned towards a target given in the base frame."""
        if not hasattr(self, "_ready_angle"):
            pin.framesForwardKinematics(self.model, self.data, READY_Q)
            tip = self.data.oMf[self.tool_frame].translation
            self._ready_angle = math.atan2(tip[1], tip[0])
        q = READY_Q.copy()
        angle = math.atan2(target_local[1], target_local[0]) - self._ready_angle
        q[0] = (angle + math.pi) % (2.0 * math.pi) - math.pi
        return q

    def solve_path(self, points_m: np.ndarray, q0: np.ndarray | None = None
                   ) -> tuple[np.ndarray, np.ndarray]:
        """IK along a path, each solve warm-started from the previous one.

        Returns:
            (K, 6) joint angles and (K,) bool success per point.

        """
        qs, oks = [], []
        q = q0
        for point in np.asarray(points_m, float).reshape(-1, 3):
            result = self.solve(point, q)
            if not result.ok:  # a fresh start from the ready pose sometimes finds the other branch
                retry = self.solve(point, None, iterations=100)
                result = retry if retry.position_error_m < result.position_error_m else result
            q = result.q
            qs.append(result.q)
            oks.append(result.ok)
        return np.array(qs).reshape(-1, 6), np.array(oks, dtype=bool)

    def reach_interval(self, height_m: float, *, step_m: float = 0.01,
                       max_radius_m: float = 1.2) -> tuple[float, float]:
        """The interval of horizontal distances from the base reachable at ``height_m``.

        The joint-limited UR5 turns its base through a full circle, so reachability is symmetric
        about the base's vertical axis; the sweep runs outward towards the table centre.

        Returns:
            (r_min, r_max) in metres; (0, 0) when nothing is reachable at that height.

        """
        origin = self.base.translation
        inward = -origin[:2] / max(float(np.linalg.norm(origin[:2])), 1e-9)
        radii = np.arange(0.1, max_radius_m + 1e-9, step_m)
        points = np.array([[*(origin[:2] + r * inward), height_m] for r in radii])
        _, ok = self.solve_path(points)
        if not ok.any():
            return 0.0, 0.0
        reachable = np.flatnonzero(ok)
        return float(radii[reachable[0]]), float(radii[reachable[-1]])


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The cross product of two 3-vectors (np.cross costs about 25 us a call, this 1 us)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
