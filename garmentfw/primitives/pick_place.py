"""Pick-and-place (one arm) and fold steps (one or two arms), against the Simulator protocol.

Each picker: grasp its pick point, lift ``lift_height_m`` straight up, carry at that height to
above its place point, lower to ``place_offset_m`` above it (the last ``approach_m`` slowly, at
``approach_speed_m_s``), release; then settle. With ``arc_height_ratio`` > 0 the lift, carry
and lowering are one arc instead (a half ellipse over the pick-to-place line). With two
pickers both move together.
"""

from __future__ import annotations

import numpy as np

from garmentfw.core import FrameCallback, Simulator
from garmentfw.errors import MalformedActionError, UnreachableError
from garmentfw.primitives._motion import (
    FrameLog,
    abandoned_result,
    assign_arms,
    check_reach,
    grasp,
    unreachable_result,
)
from garmentfw.primitives.config import CarryConfig, FoldStepConfig, PickPlaceConfig
from garmentfw.types import PrimitiveAction, PrimitiveKind, PrimitiveResult

__all__ = ["FoldStep", "PickPlace", "carry", "carry_paths", "carry_speeds"]


def carry_paths(picks: np.ndarray, places: np.ndarray, config: CarryConfig) -> list[np.ndarray]:
    """Each picker's path, metres.

    Straight (``arc_height_ratio`` 0): pick, over the pick, over the place, [approach,] release;
    the pickers carry at one height, ``lift_height_m`` above the highest pick or place point.
    Arc: pick, ``arc_segments - 1`` points of a half ellipse over the line from the pick to the
    approach point (or the release), [approach,] release; the ellipse's height is
    ``arc_height_ratio`` times the longest carry of the step, at least ``lift_height_m``. With
    ``approach_m`` > 0 a point that far above the release point starts the slow approach.
    """
    places = np.asarray(places, dtype=np.float64)
    picks = np.asarray(picks, dtype=np.float64)
    top = max(float(picks[:, 2].max()), float(places[:, 2].max())) + config.lift_height_m
    longest = float(np.linalg.norm((places - picks)[:, :2], axis=1).max())
    height = max(config.arc_height_ratio * longest, config.lift_height_m)
    paths = []
    for pick, place in zip(picks, places, strict=True):
        down = place + [0.0, 0.0, config.place_offset_m]
        approach = [down + [0.0, 0.0, config.approach_m]] if config.approach_m > 0 else []
        if config.arc_height_ratio > 0:
            end = approach[0] if approach else down
            theta = np.linspace(0.0, np.pi, config.arc_segments + 1)[1:-1]
            share = (1.0 - np.cos(theta)) / 2.0
            arc = pick + share[:, None] * (end - pick) + np.outer(np.sin(theta), [0.0, 0.0, height])
            paths.append(np.vstack([pick, arc, end, *([down] if approach else [])]))
            continue
        over_pick = np.array([pick[0], pick[1], max(top, pick[2] + config.lift_height_m)])
        over_place = np.array([place[0], place[1], over_pick[2]])
        paths.append(np.stack([pick, over_pick, over_place, *approach, down]))
    return paths


def carry_speeds(config: CarryConfig) -> list[float]:
    """The picker speed of each leg of :func:`carry_paths`' paths, metres per second."""
    legs = ([config.move_speed_m_s] * config.arc_segments if config.arc_height_ratio > 0
            else [config.lift_speed_m_s, config.move_speed_m_s, config.lift_speed_m_s])
    return legs + ([config.approach_speed_m_s] if config.approach_m > 0 else [])


def carry(sim: Simulator, action: PrimitiveAction, config: CarryConfig, *, max_grasps: int,
          on_frame: FrameCallback | None) -> PrimitiveResult:
    """Pick every grasp point, lift, carry, lower and release it at its place point.

    Raises:
        MalformedActionError: No place points, or not 1 to ``max_grasps`` grasps.
        UnreachableError: In ``error`` mode, for a path the arms cannot follow.

    """
    if action.places_world is None:
        raise MalformedActionError(f"a {action.kind.value} action needs places_world")
    picks = action.picks_world
    places = np.asarray(action.places_world, dtype=np.float64)
    if not 1 <= len(picks) <= max_grasps:
        raise MalformedActionError(
            f"{action.kind.value} takes 1 to {max_grasps} grasps, got {len(picks)}")
    arms = assign_arms(sim, action)
    log = FrameLog(on_frame, keep=config.record_frames)
    waypoints = dict(zip(arms, carry_paths(picks, places, config), strict=True))
    if not check_reach(sim, waypoints, config.on_unreachable, action.kind.value):
        return unreachable_result(sim, log, f"{action.kind.value} path")
    counts = grasp(sim, action, arms, {arm: w[0] for arm, w in waypoints.items()})
    try:
        for leg, speed in enumerate(carry_speeds(config), start=1):
            sim.move({arm: w[leg] for arm, w in waypoints.items()}, speed_m_s=speed, on_frame=log)
    except UnreachableError as error:
        return abandoned_result(sim, arms, log, error, config.on_unreachable,
                                settle_s=config.settle_time_s)
    sim.release(tuple(arms))
    sim.settle(max_time_s=config.settle_time_s, on_frame=log)
    return PrimitiveResult(observation=sim.observe(), frames=tuple(log.frames),
                           info={"grasped": dict(counts), "arms": list(arms), "wall_s": log.wall_s})


class PickPlace:
    """One arm picks a point and places it elsewhere.

    Args:
        config: Heights, speeds and the reachability policy.

    """

    kind = PrimitiveKind.PICK_PLACE

    def __init__(self, config: PickPlaceConfig | None = None) -> None:
        self.config = config or PickPlaceConfig()

    def execute(self, sim: Simulator, action: PrimitiveAction, *,
                on_frame: FrameCallback | None = None) -> PrimitiveResult:
        """Run the pick-and-place (including settling) and observe the result."""
        return carry(sim, action, self.config, max_grasps=1, on_frame=on_frame)


class FoldStep:
    """A folding heuristic's move: one or two arms pick and place at the same time.

    Args:
        config: Heights, speeds and the reachability policy.

    """

    kind = PrimitiveKind.FOLD_STEP

    def __init__(self, config: FoldStepConfig | None = None) -> None:
        self.config = config or FoldStepConfig()

    def execute(self, sim: Simulator, action: PrimitiveAction, *,
                on_frame: FrameCallback | None = None) -> PrimitiveResult:
        """Run the fold move (including settling) and observe the result."""
        return carry(sim, action, self.config, max_grasps=2, on_frame=on_frame)
