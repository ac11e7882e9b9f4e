"""Reference scenarios run in our solver and in Newton's VBD (CPU, self-contact on).

Each scenario is a list of phases (grasp/move/hold/release/free) applied identically to both
simulators from the same initial state. Reported per scenario: final coverage (projected mask
area over the flat target's), sag (height of the held points above the lowest particle, for the
phases that end held) and the mean particle distance between the two final states. Newton has
no air, so our solver runs these scenarios in vacuum (``air_density_kg_m3=0``).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["SCENARIOS", "lifted_start", "run_all", "run_scenario"]

PEER_DT_S = 1.0 / 300.0
"""Newton VBD substep, seconds (VBD is implicit; it needs no XPBD-sized steps)."""
PEER_ITERATIONS = 5
"""Newton VBD iterations per substep."""


@dataclass(frozen=True)
class Scenario:
    """A reference scenario: garment, initial pose and phases."""

    name: str
    """Scenario name."""
    category: str
    """Garment category (default shape)."""
    start: str
    """``flat`` (rest pose) or ``lifted`` (rest pose 0.3 m up, tilted by 20 degrees)."""
    phases: tuple[tuple, ...]
    """(``grasp``, keypoint names) | (``move``, offset (3,), speed) | (``hold``, s) |
    (``release``,) | (``free``, s)."""


def lifted_start(rest: np.ndarray) -> np.ndarray:
    """Rest pose tilted by 20 degrees about x and lifted so its lowest point is 0.3 m up.

    The ``lifted`` start of the scenarios and the drop that ``garmentfw bench cloth`` times.
    """
    a = math.radians(20.0)
    rot = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    pos = rest @ rot.T
    pos[:, 2] += 0.3 - pos[:, 2].min()
    return pos


SCENARIOS = (
    Scenario("towel_drop_flat", "towel", "lifted", (("free", 1.2),)),
    Scenario("towel_drop_crumpled", "towel", "flat",
             (("grasp", ("top_left",)), ("move", (0.0, 0.0, 0.7), 1.0), ("hold", 0.3),
              ("release",), ("free", 1.2))),
    Scenario("long_sleeve_drop_flat", "long_sleeve", "lifted", (("free", 1.2),)),
    Scenario("long_sleeve_drop_crumpled", "long_sleeve", "flat",
             (("grasp", ("left_shoulder",)), ("move", (0.0, 0.0, 0.8), 1.0), ("hold", 0.3),
              ("release",), ("free", 1.2))),
    Scenario("towel_two_corner_hang", "towel", "flat",
             (("grasp", ("top_left", "top_right")), ("move", (0.0, 0.0, 0.7), 0.8),
              ("hold", 1.0))),
    Scenario("towel_lift_and_swing", "towel", "flat",
             (("grasp", ("top_left", "top_right")), ("move", (0.0, 0.0, 0.6), 0.8),
              ("move", (0.0, 0.3, 0.0), 1.0), ("move", (0.0, -0.5, -0.55), 1.0),
              ("release",), ("free", 1.0))),
)
"""The reference scenarios of ``garmentfw bench cloth --fidelity``."""


def _play(scenario: Scenario, mesh, dt: float, step: Callable, positions: Callable,
          hold: Callable) -> None:
    """Drive one simulator through the phases: ``hold(indices)``, ``step(held_positions)``."""
    held = np.zeros(0, np.int64)
    offsets = np.zeros((0, 3))
    picker: np.ndarray = np.zeros(3)
    for phase in scenario.phases:
        kind = phase[0]
        if kind == "grasp":
            x = positions()
            held = np.concatenate([mesh.keypoints[n] for n in phase[1]]).astype(np.int64)
            picker = x[held].mean(axis=0)
            offsets = x[held] - picker
            hold(held)
        elif kind == "move":
            delta, speed = np.asarray(phase[1], float), float(phase[2])
            steps = max(1, math.ceil(np.linalg.norm(delta) / (speed * dt)))
            start = picker.copy()
            for k in range(1, steps + 1):
                picker = start + delta * (k / steps)
                step(picker + offsets)
        elif kind == "hold":
            for _ in range(round(phase[1] / dt)):
                step(picker + offsets)
        elif kind == "release":
            held = np.zeros(0, np.int64)
            offsets = np.zeros((0, 3))
            hold(held)
        elif kind == "free":
            for _ in range(round(phase[1] / dt)):
                step(None)


def _ours(scenario: Scenario, mesh, start: np.ndarray) -> np.ndarray:
    from garmentfw_sapien_cloth.solver import (
        ClothControl,
        ClothSolver,
        Grasp,
        SolverConfig,
        model_from_mesh,
    )

    vacuum = SolverConfig(thickness_m=mesh.layer_gap_m, air_density_kg_m3=0.0)  # as the peer
    solver = ClothSolver(model_from_mesh(mesh, mass_kg=0.5, stiffness=0.9, config=vacuum))
    state, control = solver.state(start), ClothControl()
    held: list[np.ndarray] = [np.zeros(0, np.int64)]

    def hold(indices: np.ndarray) -> None:
        held[0] = indices
        control.release("p")
        if len(indices):
            control.grasps["p"] = Grasp(indices.astype(np.int32), np.zeros((len(indices), 3)),
                                        np.zeros(3))

    def step(targets: np.ndarray | None) -> None:
        if targets is not None and "p" in control.grasps:
            control.grasps["p"].offsets = targets
            control._flat = None
        solver.step(state, state, control)

    _play(scenario, mesh, solver.model.config.dt_s, step, lambda: state.positions, hold)
    return state.positions.copy()


def _peer(scenario: Scenario, mesh, start: np.ndarray) -> np.ndarray:
    from garmentfw_sapien_cloth.bench.peer import NewtonCloth

    sim = NewtonCloth(mesh.rest_positions.astype(np.float64), mesh.triangles, start,
                      mass_kg=0.5, dt_s=PEER_DT_S, solver="vbd", iterations=PEER_ITERATIONS,
                      radius_m=0.5 * mesh.layer_gap_m, self_contact=True)
    _play(scenario, mesh, PEER_DT_S, sim.step, sim.positions, sim.hold)
    return sim.positions()


def run_scenario(scenario: Scenario) -> dict:
    """Run one scenario in both simulators and compare."""
    from garmentfw.camera import top_down_camera
    from garmentfw.garments import build_mesh, default_spec, target

    mesh = build_mesh(default_spec(scenario.category))
    rest = mesh.rest_positions.astype(np.float64)
    start = lifted_start(rest) if scenario.start == "lifted" else rest.copy()
    t0 = time.perf_counter()
    ours = _ours(scenario, mesh, start)
    t1 = time.perf_counter()
    theirs = _peer(scenario, mesh, start)
    t2 = time.perf_counter()
    cam = top_down_camera()
    flat = float(target(mesh, cam).mask.sum())

    def coverage(x: np.ndarray) -> float:
        return float(target(mesh, cam, positions=x).mask.sum()) / flat

    ends_held = scenario.phases[-1][0] == "hold"
    names = next(p[1] for p in scenario.phases if p[0] == "grasp") if ends_held else ()
    held = np.concatenate([mesh.keypoints[n] for n in names]) if names else None

    def sag(x: np.ndarray) -> float:
        return float(x[held, 2].mean() - x[:, 2].min()) if held is not None else float("nan")

    return {
        "scenario": scenario.name, "particles": mesh.particle_count,
        "coverage_ours": coverage(ours), "coverage_vbd": coverage(theirs),
        "sag_ours_m": sag(ours), "sag_vbd_m": sag(theirs),
        "mean_distance_m": float(np.linalg.norm(ours - theirs, axis=1).mean()),
        "wall_ours_s": t1 - t0, "wall_vbd_s": t2 - t1,
    }


def run_all() -> list[dict]:
    """All reference scenarios (progress on stderr)."""
    rows = []
    for s in SCENARIOS:
        rows.append(run_scenario(s))
        print(f"{s.name}: done ({rows[-1]['wall_vbd_s']:.0f} s in VBD)", file=sys.stderr,
              flush=True)
    return rows
