"""Simulator: the garment world that primitives act on."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Protocol, runtime_checkable

import numpy as np

from garmentfw.types import ArmBase, Frame, Observation, PrivilegedState, TaskSpec

FrameCallback = Callable[[Frame], None]
"""Receives dense samples while the simulator moves the grippers."""


@runtime_checkable
class Simulator(Protocol):
    """A garment simulator with grippers that follow waypoints.

    Primitives are written against this interface: they grasp, move the grippers along
    waypoints, release and let the cloth settle. Arms are named ``left`` and ``right``.
    """

    arms: tuple[str, ...]
    """Names of the arms, e.g. ``("left", "right")``."""

    def reset(self, task: TaskSpec) -> Observation:
        """Load the task's garment in its initial (crumpled) state and observe it.

        Deterministic: the same task gives the same observation.
        """
        ...

    def observe(self) -> Observation:
        """Render the current state."""
        ...

    def arm_bases(self) -> tuple[ArmBase, ...]:
        """The arms' bases and reach, as every observation reports them (:attr:`Observation.arms`).

        Primitives read them here to choose arms without rendering an observation.
        """
        ...

    def state(self) -> PrivilegedState:
        """Privileged ground truth: particle and keypoint positions."""
        ...

    def grasp(self, points_world: Mapping[str, np.ndarray]) -> Mapping[str, int]:
        """Close each named arm's gripper at a world point (metres).

        Returns:
            Arm name -> number of cloth particles grasped (0 means a miss).

        """
        ...

    def move(
        self,
        targets_world: Mapping[str, np.ndarray],
        *,
        speed_m_s: float,
        on_frame: FrameCallback | None = None,
    ) -> None:
        """Move the named grippers in straight lines to their targets at a speed in m/s."""
        ...

    def release(self, arms: tuple[str, ...] | None = None) -> None:
        """Open the grippers of ``arms`` (all when None)."""
        ...

    def settle(self, *, max_time_s: float, on_frame: FrameCallback | None = None) -> None:
        """Step the cloth until it rests or ``max_time_s`` simulated seconds pass.

        Grippers that hold cloth keep holding it where they are (the fling lets the lifted
        cloth hang still this way); after a release nothing is held.
        """
        ...

    def close(self) -> None:
        """Release resources (renderer, worker threads)."""
        ...


@runtime_checkable
class ReachMapSimulator(Simulator, Protocol):
    """A simulator that also knows, per pixel of its top-down camera, where each arm can grasp.

    The SAPIEN simulator computes them by inverse kinematics at every grasp height; the
    spatial action masks use them (:attr:`Observation.reach_maps`), and ``garmentfw act`` takes
    them from the recipe's simulator for real input.
    """

    def reach_maps(self) -> Mapping[str, np.ndarray]:
        """Arm name -> (H, W) bool map of the top-down pixels the arm can grasp at."""
        ...
