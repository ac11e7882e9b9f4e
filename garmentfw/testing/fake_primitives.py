"""Straight-line primitives for unit tests of the core (the real ones are in garmentfw.primitives)."""

from __future__ import annotations

import numpy as np

from garmentfw.core.simulator import FrameCallback, Simulator
from garmentfw.types import PrimitiveAction, PrimitiveKind, PrimitiveResult

__all__ = ["FakePrimitive"]


class FakePrimitive:
    """Grasp, lift 0.1 m, move to the places (or spread a fling 0.1 m apart), drop, settle."""

    def __init__(self, kind: PrimitiveKind = PrimitiveKind.PICK_PLACE) -> None:
        self.kind = kind

    def execute(
        self, sim: Simulator, action: PrimitiveAction, *, on_frame: FrameCallback | None = None
    ) -> PrimitiveResult:
        """Run the action with straight moves at 1 m/s."""
        arms = action.arms or sim.arms[: len(action.picks_world)]
        picks = {arm: action.picks_world[i] for i, arm in enumerate(arms)}
        counts = sim.grasp(picks)
        lift = np.array([0.0, 0.0, 0.1])
        if action.places_world is not None:
            ends = {arm: action.places_world[i] for i, arm in enumerate(arms)}
        else:
            centre = np.mean(action.picks_world, axis=0)
            ends = {a: p + 0.1 * (p - centre) / max(np.linalg.norm(p - centre), 1e-9)
                    for a, p in picks.items()}
        sim.move({a: p + lift for a, p in picks.items()}, speed_m_s=1.0, on_frame=on_frame)
        sim.move({a: p + lift for a, p in ends.items()}, speed_m_s=1.0, on_frame=on_frame)
        sim.release()
        sim.settle(max_time_s=1.0, on_frame=on_frame)
        return PrimitiveResult(observation=sim.observe(), info={"grasped": dict(counts)})
