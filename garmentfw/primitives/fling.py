"""The dual-arm fling of APS-Net (Eq. 11), written against the Simulator protocol only.

Phases: grasp both points; lift them to ``h_l`` above the fling centre with the grasp line along
world x; stretch apart in small steps until the cloth is taut (or ``max_width_m``); then Eq. 11 in
the fling frame, ``(0, 0, h_l) -> (0, f_m, h_l) -> (0, f_m - b_m, h_l) -> (0, f_m, h_p)``;
release and settle.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from garmentfw.core import FrameCallback, Simulator
from garmentfw.errors import MalformedActionError, UnreachableError
from garmentfw.primitives._motion import (
    FrameLog,
    abandoned_result,
    arm_bases,
    assign_arms,
    check_reach,
    cloth_tension_n,
    grasp,
    privileged_sag_m,
    unreachable_result,
)
from garmentfw.primitives.config import FlingConfig
from garmentfw.types import PrimitiveAction, PrimitiveKind, PrimitiveResult

__all__ = ["RISE_M", "Fling", "fling_plan", "fling_waypoints"]

RISE_M = 0.1
"""Height the pickers first rise straight up from the grasp, metres."""


def fling_waypoints(config: FlingConfig, width_m: float, forward_m: float,
                    backward_m: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """Eq. 11 as (left, right) picker positions, metres, after the lift at ``width_m`` apart."""
    cx, cy = config.centre_xy_m
    half = 0.5 * width_m
    h_l, h_p = config.lift_height_m, config.place_height_m
    path = [(0.0, h_l), (forward_m, h_l), (forward_m - backward_m, h_l), (forward_m, h_p)]
    return [(np.array([cx - half, cy + y, z]), np.array([cx + half, cy + y, z])) for y, z in path]


def fling_plan(config: FlingConfig, p_left: np.ndarray,
               p_right: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (K, 3) paths, metres, each picker must be able to follow before a fling starts.

    Grasp, rise :data:`RISE_M`, go to the lift point above the fling centre, then the swing of
    the widest stretch (``max_width_m``) with the forward and backward distances a hang of
    ``lift_height_m`` would give. The swing actually flown is checked again after the stretch.
    """
    c = config
    width = min(float(np.linalg.norm(p_right[:2] - p_left[:2])), c.max_width_m)
    f_guess = c.forward_m if c.forward_m is not None else c.amplitude_factor * c.lift_height_m
    b_guess = c.backward_m if c.backward_m is not None else c.backward_factor * f_guess
    worst = fling_waypoints(c, c.max_width_m, f_guess, b_guess)
    lift = fling_waypoints(c, width, 0.0, 0.0)[0]
    rise = np.array([0.0, 0.0, RISE_M])
    return (np.stack([p_left, p_left + rise, lift[0], *(w[0] for w in worst)]),
            np.stack([p_right, p_right + rise, lift[1], *(w[1] for w in worst)]))


class Fling:
    """Two arms grasp two points and fling the cloth flat.

    Args:
        config: Heights, widths, speeds and the reachability policy.

    """

    kind = PrimitiveKind.FLING

    def __init__(self, config: FlingConfig | None = None) -> None:
        self.config = config or FlingConfig()

    def execute(self, sim: Simulator, action: PrimitiveAction, *,
                on_frame: FrameCallback | None = None) -> PrimitiveResult:
        """Run the fling to completion (including settling) and observe the result.

        Raises:
            MalformedActionError: Not two grasp points, or arms the simulator does not have.
            UnreachableError: In ``error`` mode, for a path the arms cannot follow.

        """
        c = self.config
        picks = action.picks_world
        if len(picks) != 2:
            raise MalformedActionError(f"a fling needs 2 grasp points, got {len(picks)}")
        from garmentfw.spatial import fling_arms  # spatial loads OpenCV: on use

        bases = arm_bases(sim)
        arms = assign_arms(sim, action, bases=bases)
        log = FrameLog(on_frame, keep=c.record_frames)
        # the arm whose base has the smaller x holds the -x end of the grasp line
        first = 0 if arms[0] == fling_arms(bases)[0] else 1
        left, right = arms[first], arms[1 - first]
        p_left, p_right = picks[first], picks[1 - first]
        path_left, path_right = fling_plan(c, p_left, p_right)  # grasp, risen, lift, swing...
        if not check_reach(sim, {left: path_left, right: path_right}, c.on_unreachable, "fling"):
            return unreachable_result(sim, log, "fling path")
        counts = grasp(sim, action, arms, {left: p_left, right: p_right})
        width = min(float(np.linalg.norm(p_right[:2] - p_left[:2])), c.max_width_m)
        try:
            return self._after_grasp(sim, (left, right), (path_left[1], path_right[1]),
                                     (path_left[2], path_right[2]), width, counts, log)
        except UnreachableError as error:
            return abandoned_result(sim, (left, right), log, error, c.on_unreachable,
                                    settle_s=c.settle_time_s)

    def _after_grasp(self, sim: Simulator, arms: tuple[str, str], risen: tuple[np.ndarray, np.ndarray],
                     lift: tuple[np.ndarray, np.ndarray], width: float, counts: Mapping[str, int],
                     log: FrameLog) -> PrimitiveResult:
        """Rise, lift, stretch, swing, lay down and release (the grasp is held), then observe."""
        c = self.config
        left, right = arms
        sim.move({left: risen[0], right: risen[1]}, speed_m_s=c.lift_speed_m_s, on_frame=log)
        sim.move({left: lift[0], right: lift[1]}, speed_m_s=c.lift_speed_m_s, on_frame=log)
        width, reading = self._stretch(sim, left, right, width, log)
        hang = float(lift[0][2] - sim.state().particle_positions[:, 2].min())
        forward = c.forward_m if c.forward_m is not None else c.amplitude_factor * hang
        backward = c.backward_m if c.backward_m is not None else c.backward_factor * forward
        swing = fling_waypoints(c, width, forward, backward)
        reachable = check_reach(sim, {left: np.stack([w[0] for w in swing]),
                                      right: np.stack([w[1] for w in swing])},
                                c.on_unreachable, "fling swing")
        if reachable:
            speeds = (c.swing_speed_m_s, c.swing_speed_m_s, c.lay_speed_m_s)
            for (a, b), speed in zip(swing[1:], speeds, strict=True):
                sim.move({left: a, right: b}, speed_m_s=speed, on_frame=log)
        else:  # lay the cloth down where it hangs and report the action as unreachable
            lay = fling_waypoints(c, width, 0.0, 0.0)[-1]
            sim.move({left: lay[0], right: lay[1]}, speed_m_s=c.lay_speed_m_s, on_frame=log)
        sim.release((left, right))
        sim.settle(max_time_s=c.settle_time_s, on_frame=log)
        info = {"grasped": dict(counts), "width_m": width, **reading, "forward_m": forward,
                "backward_m": backward, "hang_m": hang, "wall_s": log.wall_s}
        return PrimitiveResult(observation=sim.observe(), frames=tuple(log.frames),
                               reachable=reachable, info=info)

    def _stretch(self, sim: Simulator, left: str, right: str, width: float,
                 log: FrameLog) -> tuple[float, dict[str, float]]:
        """Pull the pickers apart until the cloth between them is taut, or ``max_width_m``.

        The cloth first hangs still for up to ``hang_s``. Taut: with force sensors
        (:class:`TautnessSensor`), the tension along the grasp line, read after each step,
        reaches ``taut_tension_ratio`` x the load each gripper carried while hanging still;
        without them, the privileged top-edge sag falls below ``taut_sag_m``. Returns the
        width (metres) and the last reading (``tension_n`` and ``load_n``, or ``sag_m``).
        """
        c = self.config
        cx, cy = c.centre_xy_m

        def at(apart: float) -> dict[str, np.ndarray]:
            return {left: np.array([cx - apart / 2, cy, c.lift_height_m]),
                    right: np.array([cx + apart / 2, cy, c.lift_height_m])}

        sim.settle(max_time_s=c.hang_s, on_frame=log)  # let the lifted cloth stop swinging
        along = np.array([1.0, 0.0, 0.0])  # the grasp line, left to right
        sensed = cloth_tension_n(sim, (left, right), along)
        load = sensed[1] if sensed is not None else 0.0
        while True:
            if sensed is not None:
                reading = {"tension_n": sensed[0], "load_n": load}
                taut = sensed[0] >= c.taut_tension_ratio * max(load, 1e-3)
            else:
                grippers = at(width)
                sag = privileged_sag_m(sim.state().particle_positions, grippers[left],
                                       grippers[right])
                reading = {"sag_m": sag}
                taut = sag <= c.taut_sag_m
            if taut or width >= c.max_width_m - 1e-9:
                return width, reading
            width = min(width + c.stretch_step_m, c.max_width_m)
            sim.move(at(width), speed_m_s=c.lift_speed_m_s, on_frame=log)
            sensed = cloth_tension_n(sim, (left, right), along)
