"""Pick-and-place (one arm) and fold steps (one or two arms), against the Simulator protocol.

Each picker: grasp its pick point, lift ``lift_height_m`` straight up, carry at that height to
above its place point, lower to ``place_offset_m`` above it (the last ``approach_m`` slowly, at
``approach_speed_m_s``), release; then settle. With two pickers both move together.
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

__all__ = ["FoldStep", "PickPlace", "carry", "carry_paths"]


def carry_paths(picks: np.ndarray, places: np.ndarray, config: CarryConfig) -> list[np.ndarray]:
    """Each picker's path, metres: pick, over the pick, over the place, [approach,] release.

    The pickers carry at one height, ``lift_height_m`` above the highest pick or place point;
    with ``approach_m`` > 0 the path has a fifth point that far above the release point, where
    the slow approach starts. Rows: (4 or 5, 3).
    """
    places = np.asarray(places, dtype=np.float64)
    top = max(float(picks[:, 2].max()), float(places[:, 2].max())) + config.lift_height_m
    paths = []
    for pick, place in zip(picks, places, strict=True):
        over_pick = np.array([pick[0], pick[1], max(top, pick[2] + config.lift_height_m)])
        over_place = np.array([place[0], place[1], over_pick[2]])
        down = place + [0.0, 0.0, config.place_offset_m]
        approach = [down + [0.0, 0.0, config.approach_m]] if config.approach_m > 0 else []
        paths.append(np.stack([pick, over_pick, over_place, *approach, down]))
    return paths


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
    speeds = [config.lift_speed_m_s, config.move_speed_m_s, config.lift_speed_m_s]
    if config.approach_m > 0:
        speeds.append(config.approach_speed_m_s)
    try:
        for leg, speed in enumerate(speeds, start=1):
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
