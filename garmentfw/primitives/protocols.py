"""Optional simulator capabilities that primitives use when a simulator has them."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["PrivilegedGrasp", "ReachabilityAware", "TautnessSensor"]


@runtime_checkable
class ReachabilityAware(Protocol):
    """A simulator that can tell whether its arms can follow gripper paths."""

    def reachable(self, paths: Mapping[str, np.ndarray]) -> Mapping[str, bool]:
        """Arm name -> whether it can follow its (K, 3) polyline path (metres) from where it is."""
        ...


@runtime_checkable
class TautnessSensor(Protocol):
    """A simulator whose grippers carry force sensors (the fling stretches by them)."""

    def gripper_forces_n(self, arms: tuple[str, ...]) -> Mapping[str, np.ndarray]:
        """Arm name -> (3,) force the cloth exerts on that gripper, newtons, world frame.

        As a wrist force sensor reads it, filtered over the last short stretch of simulated
        time; zero for an empty gripper.
        """
        ...


@runtime_checkable
class PrivilegedGrasp(Protocol):
    """A simulator that can grasp a keypoint's own particles (for privileged experts)."""

    def grasp_keypoints(self, keypoints: Mapping[str, str]) -> Mapping[str, int]:
        """Arm name -> keypoint name: hold the keypoint's particle group, wherever it lies.

        Returns:
            Arm name -> number of particles grasped.

        """
        ...
