"""Solver API: grasps, errors, determinism, crumpling."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from garmentfw_sapien_cloth.solver import (
    ClothControl,
    ClothSolver,
    SolverConfig,
    build_model,
    crumple,
    model_from_mesh,
    straight_path,
)

from garmentfw.errors import SimulationError
from garmentfw.garments import build_mesh, default_spec
from garmentfw.tasks import StoredTaskSampler, StoredTasksConfig, make_task
from garmentfw.types import CrumpleDrop


def test_solver_grasp_attach_drive_release() -> None:
    mesh = build_mesh(default_spec("towel"))
    solver = ClothSolver(model_from_mesh(mesh))
    state, control = solver.state(), ClothControl()
    point = state.positions[0].copy()
    grasp = control.attach("left", state, point, 0.03)
    inside = np.flatnonzero(np.linalg.norm(state.positions - point, axis=1) <= 0.03)
    assert set(grasp.indices.tolist()) == set(inside.tolist())
    assert len(control.attach("miss", state, point + [0, 0, 1.0], 0.03).indices) == 0
    control.release("miss")
    goal = point + np.array([0.004, 0.0, 0.006])  # a few mm per substep
    control.drive("left", goal)
    solver.step(state, state, control)
    assert np.allclose(state.positions[grasp.indices], goal + grasp.offsets)
    control.release("left")
    assert control.arrays()[2].size == 0


def test_solver_follow_equals_driving_every_substep() -> None:
    """One compiled call along a picker path gives bitwise the substeps of stepping one by one
    (and of ``simulate``); paths of unequal length are refused."""
    mesh = build_mesh(default_spec("towel"))
    model = model_from_mesh(mesh)
    start = mesh.rest_positions.astype(np.float64)
    pick = start[np.argmax(start[:, 0] + start[:, 1])].copy()
    path = pick + np.linspace(0.0, 1.0, 120)[:, None] * np.array([-0.1, 0.0, 0.2])
    results = []
    for fused in (True, False):
        solver = ClothSolver(model)
        state, control = solver.state(start), ClothControl()
        control.attach("right", state, pick, 0.03)
        if fused:
            solver.follow(state, control, {"right": path})
            solver.simulate(state, control, 0.1)
        else:
            for point in path:
                control.drive("right", point)
                solver.step(state, state, control)
            for _ in range(60):
                solver.step(state, state, control)
        results.append(state)
    np.testing.assert_array_equal(results[0].positions, results[1].positions)
    assert results[0].time_s == results[1].time_s and results[0].step_count == 180
    with pytest.raises(ValueError, match="lengths"):
        ClothSolver(model).follow(solver.state(start), control,
                                  {"right": path, "left": path[:5]})


def test_solver_divergence_names_task_and_step() -> None:
    mesh = build_mesh(default_spec("towel"))
    solver = ClothSolver(model_from_mesh(mesh, label="towel/test/hard/00003"))
    state = solver.state()
    solver.step(state, state, None)
    state.positions[5] = np.nan
    with pytest.raises(SimulationError, match=r"towel/test/hard/00003 diverged at step 2"):
        solver.step(state, state, None)


def test_solver_rejects_bad_inputs() -> None:
    mesh = build_mesh(default_spec("towel"))
    with pytest.raises(SimulationError, match="mass"):
        model_from_mesh(mesh, mass_kg=2.5)
    with pytest.raises(SimulationError, match="degenerate"):
        build_model(np.zeros((3, 3)), np.array([[0, 1, 2]]))


@pytest.mark.parametrize(("mass", "stiffness"), [(0.2, 0.0), (2.0, 1.0), (0.2, 1.0), (2.0, 0.0)])
def test_solver_crumple_stable_over_parameter_range(mass: float, stiffness: float) -> None:
    task = make_task("towel", "train", 11)
    task = type(task)(**{**task.__dict__, "mass_kg": mass, "stiffness": stiffness})
    x = crumple(task)
    assert np.isfinite(x).all()
    assert x[:, 2].min() >= 0.006 - 1e-6 and x[:, 2].max() < 0.3
    assert np.abs(x[:, :2]).max() < 0.72
    model = model_from_mesh(build_mesh(task.garment))
    e = model.pairs[model.kind == 0]
    strain = np.linalg.norm(x[e[:, 0]] - x[e[:, 1]], axis=1) / model.rest_length[model.kind == 0]
    assert abs(strain.mean() - 1.0) < 0.03


def test_solver_crumple_is_deterministic_and_reproduces_stored_set() -> None:
    stored = StoredTaskSampler(StoredTasksConfig(category="towel"))[0]
    fresh = make_task("towel", "test", 0)
    assert stored == fresh and isinstance(fresh.crumple, CrumpleDrop)  # the same typed task
    a, b = crumple(fresh), crumple(fresh)
    assert np.array_equal(a, b)
    assert stored.initial_positions is not None
    assert np.linalg.norm(a - stored.initial_positions, axis=1).max() < 1e-4  # quantisation
    cached = crumple(stored)  # cached positions are returned as they are, not simulated again
    assert cached.dtype == np.float32
    np.testing.assert_array_equal(cached, stored.initial_positions)


def test_solver_crumple_without_record_settles_the_flat_garment() -> None:
    """A task with no crumple record starts flat: the rest pose, settled and centred."""
    task = dataclasses.replace(make_task("towel", "train", 11), crumple=None)
    x = crumple(task)
    rest = build_mesh(task.garment).rest_positions
    assert np.abs(x[:, :2].mean(axis=0)).max() < 1e-6
    centred = rest[:, :2] - rest[:, :2].mean(axis=0)
    assert np.linalg.norm(x[:, :2] - centred, axis=1).max() < 0.01
    assert x[:, 2].min() >= 0.0 and x[:, 2].max() < 0.02


def test_solver_dt_override_and_no_self_collision() -> None:
    mesh = build_mesh(default_spec("towel"))
    solver = ClothSolver(model_from_mesh(mesh, config=SolverConfig(self_collision=False)))
    state = solver.state(mesh.rest_positions + np.array([0.0, 0.0, 0.2]))
    solver.step(state, state, None, dt=0.002)
    assert state.time_s == pytest.approx(0.002)
    assert solver.candidate_count == 0


def test_solver_settle_in_frames_moves_the_cloth_as_without() -> None:
    """Ending kernel calls at frames (the simulator's settle) changes nothing but the calls."""
    mesh = build_mesh(default_spec("towel"))
    model = model_from_mesh(mesh)
    start = mesh.rest_positions + np.array([0.0, 0.0, 0.1])
    plain, framed = ClothSolver(model), ClothSolver(model)
    a, b = plain.state(start), framed.state(start)
    times: list[float] = []
    rested_a = plain.settle(a, max_time_s=0.5)
    rested_b = framed.settle(b, max_time_s=0.5, frame_interval_s=1 / 30,
                             on_frame=lambda: times.append(b.time_s))
    assert rested_a == rested_b and a.step_count == b.step_count > 0
    np.testing.assert_array_equal(a.positions, b.positions)
    every = round(1 / 30 / model.config.dt_s)  # substeps per frame
    assert len(times) == b.step_count // every > 3
    np.testing.assert_allclose(np.diff(times), every * model.config.dt_s, rtol=1e-9)


def test_solver_settle_stops_at_rest_or_at_the_time_limit() -> None:
    mesh = build_mesh(default_spec("towel"))
    solver = ClothSolver(model_from_mesh(mesh))
    state = solver.state(mesh.rest_positions + np.array([0.0, 0.0, 0.3]))
    assert not solver.settle(state, max_time_s=0.1)  # still falling after 0.1 s
    assert state.time_s == pytest.approx(0.1)
    assert solver.settle(state, max_time_s=3.0, speed_m_s=0.05)
    assert state.max_speed() < 0.05 and state.time_s < 3.1


def test_straight_path_is_evenly_spaced_towards_the_end() -> None:
    start, end = np.array([0.1, -0.2, 0.05]), np.array([0.3, 0.1, 0.4])
    path = straight_path(start, end, 7)
    assert path.shape == (7, 3)
    steps = np.diff(path, axis=0, prepend=start[None])
    np.testing.assert_allclose(steps, np.broadcast_to((end - start) / 7, steps.shape))
    np.testing.assert_allclose(path[-1], end, atol=1e-15)
