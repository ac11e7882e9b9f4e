"""``garmentfw bench sim [--json]``: wall time of one fling and one pick-and-place, render time.

Runs on the default observation (128x128) with the default long-sleeve training task 0
(crumpled by the solver). Everything is warmed up first (shader and kernel compilation), then:
one fling at the garment's two extreme mask points, including settling; one pick-and-place of
the garment's topmost particle 0.15 m towards the table centre, including settling; and the
median milliseconds of ``observe()`` (cloth mesh upload + RGB-D + segmentation) over 50 calls.
The fling and the pick-and-place are deterministic: they are repeated ``rounds`` times from the
same reset and the fastest run counts (the others only saw more load from other processes).
Goals (issue 4): fling <= 1.0 s, pick-and-place <= 0.5 s, render <= 10 ms.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from typing import TYPE_CHECKING

import numpy as np

from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind

if TYPE_CHECKING:
    from garmentfw_sapien_cloth.simulator import SapienClothSimulator

__all__ = ["extreme_mask_points", "main", "reachable_pick_place"]

GOALS = {"fling_s": 1.0, "pick_place_s": 0.5, "render_ms": 10.0}


def extreme_mask_points(observation: Observation) -> np.ndarray:
    """World points (2, 3) of the garment's leftmost and rightmost mask pixels, metres.

    The pixels are back-projected with their depth (:func:`garmentfw.camera.pixel_to_world`),
    so the points lie on the cloth's top surface: two far-apart grasp points for a fling.
    """
    from garmentfw.camera import pixel_to_world

    rows, cols = np.nonzero(observation.mask)
    i, j = int(np.argmin(cols)), int(np.argmax(cols))
    pixels = np.array([[rows[i], cols[i]], [rows[j], cols[j]]], dtype=float)
    depth = observation.depth[rows[[i, j]], cols[[i, j]]]
    return pixel_to_world(observation.camera, pixels, depth_m=depth)


def reachable_pick_place(sim: SapienClothSimulator, positions: np.ndarray) -> PrimitiveAction:
    """The pick-and-place the benchmark times: a real, reachable one.

    The highest particle whose move 0.15 m towards the table centre the nearer arm can follow
    along the default PickPlace path.
    """
    from garmentfw.primitives import PickPlaceConfig
    from garmentfw.primitives.pick_place import carry_paths

    config = PickPlaceConfig()
    for index in np.argsort(-positions[:, 2])[:200]:
        pick = positions[int(index)].astype(float)
        towards = -pick[:2] / max(float(np.linalg.norm(pick[:2])), 1e-6)
        place = np.array([pick[0] + 0.15 * towards[0], pick[1] + 0.15 * towards[1], 0.0])
        (path,) = carry_paths(pick[None], place[None], config)
        arm = "left" if pick[0] < 0 else "right"
        if sim.reachable({arm: path})[arm]:
            return PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=pick[None],
                                   places_world=place[None], arms=(arm,))
    raise RuntimeError("no reachable pick-and-place on this state")


def measure(*, task_index: int = 0, render_calls: int = 50, rounds: int = 3) -> dict:
    """Run the three measurements; returns the JSON fields (and a few extras)."""
    from garmentfw.primitives import Fling, PickPlace
    from garmentfw.tasks import make_task
    from garmentfw_sapien_cloth.simulator import SapienClothSimulator

    sim = SapienClothSimulator()
    try:
        task = make_task("long_sleeve", "train", task_index)
        first = sim.reset(task)  # compiles shaders and kernels
        sim.observe()
        fling = PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=extreme_mask_points(first))
        fling_runs, pick_place_runs = [], []
        for _ in range(rounds):
            first = sim.reset(task)
            start = time.perf_counter()
            result = Fling().execute(sim, fling)
            fling_runs.append(time.perf_counter() - start)
            fling_sim_s = result.observation.sim_time_s - first.sim_time_s
            assert result.observation.state is not None  # this simulator always sets it
            action = reachable_pick_place(sim, result.observation.state.particle_positions)
            before = sim.observe().sim_time_s
            start = time.perf_counter()
            result = PickPlace().execute(sim, action)
            pick_place_runs.append(time.perf_counter() - start)
            pick_place_sim_s = result.observation.sim_time_s - before
            assert result.reachable, "the benchmark's pick-and-place must be reachable"
        fling_s, pick_place_s = min(fling_runs), min(pick_place_runs)
        times = []
        for _ in range(render_calls):
            start = time.perf_counter()
            sim.observe()
            times.append(time.perf_counter() - start)
        return {
            "fling_s": fling_s,
            "pick_place_s": pick_place_s,
            "render_ms": 1000.0 * float(np.median(times)),
            "fling_runs_s": [round(t, 4) for t in fling_runs],
            "pick_place_runs_s": [round(t, 4) for t in pick_place_runs],
            "fling_sim_s": fling_sim_s,
            "pick_place_sim_s": pick_place_sim_s,
            "particles": int(sim.state().particle_positions.shape[0]),
        }
    finally:
        sim.close()


def main(argv: list[str]) -> int:
    """Entry point of ``garmentfw bench sim``."""
    parser = argparse.ArgumentParser(prog="garmentfw bench sim", description=__doc__.split("\n")[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--task", type=int, default=0, help="long-sleeve training task index")
    parser.add_argument("--rounds", type=int, default=3,
                        help="repeat the fling and pick-and-place, report the fastest")
    args = parser.parse_args(argv)
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    result = measure(task_index=args.task, rounds=max(1, args.rounds))
    if args.json:
        print(json.dumps({k: round(v, 4) if isinstance(v, float) else v for k, v in result.items()}))
        return 0
    for key, goal in GOALS.items():
        value = result[key]
        verdict = "meets" if value <= goal else "misses"
        print(f"{key:14s} {value:8.3f}   goal <= {goal:g} ({verdict}; {value / goal:.2f}x the goal)")
    print(f"simulated: fling {result['fling_sim_s']:.2f} s, pick-and-place "
          f"{result['pick_place_sim_s']:.2f} s; {result['particles']} particles")
    return 0
