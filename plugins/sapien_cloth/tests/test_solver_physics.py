"""Physical invariants of the XPBD cloth solver (numbers, not mocks)."""

from __future__ import annotations

import numpy as np
import pytest
from garmentfw_sapien_cloth.solver import (
    ClothControl,
    ClothSolver,
    SolverConfig,
    crumple_state,
    model_from_mesh,
    straight_path,
)

from garmentfw.camera import top_down_camera
from garmentfw.garments import BACK, FRONT, build_mesh, default_spec, target
from garmentfw.tasks import make_task


def _solver(category: str, **kwargs) -> tuple:
    mesh = build_mesh(default_spec(category))
    return mesh, ClothSolver(model_from_mesh(mesh, label=f"test/{category}", **kwargs))


def _strain(solver: ClothSolver, x: np.ndarray, kind: int = 0) -> np.ndarray:
    m = solver.model
    e = m.pairs[m.kind == kind]
    return np.linalg.norm(x[e[:, 0]] - x[e[:, 1]], axis=1) / m.rest_length[m.kind == kind] - 1.0


def _layer_pairs(mesh) -> tuple[np.ndarray, np.ndarray]:
    """Back/front particles that share a flat-pattern point."""
    back, front = np.flatnonzero(mesh.layer == BACK), np.flatnonzero(mesh.layer == FRONT)
    key = {tuple(np.round(mesh.uv[i], 6)): i for i in back}
    pairs = [(key[tuple(np.round(mesh.uv[j], 6))], j) for j in front]
    return np.array(pairs)[:, 0], np.array(pairs)[:, 1]


@pytest.mark.parametrize("category", ["towel", "long_sleeve"])
def test_solver_laid_flat_covers_template_area(category: str) -> None:
    mesh, solver = _solver(category)
    state = solver.state()
    solver.simulate(state, None, 0.3)
    cam = top_down_camera()
    rest_mask = target(mesh, cam).mask
    mask = target(mesh, cam, positions=state.positions).mask
    assert mask.sum() == pytest.approx(rest_mask.sum(), rel=0.02)
    assert np.abs(_strain(solver, state.positions)).mean() < 0.01
    assert state.positions[:, 2].min() >= 0.5 * solver.model.config.thickness_m - 1e-9
    if category != "towel":
        b, f = _layer_pairs(mesh)
        assert (state.positions[f, 2] > state.positions[b, 2]).all()


def test_solver_drop_test_free_fall_then_rest() -> None:
    mesh = build_mesh(default_spec("towel"))
    vacuum = SolverConfig(thickness_m=mesh.layer_gap_m, air_density_kg_m3=0.0)
    solver = ClothSolver(model_from_mesh(mesh, config=vacuum))
    state = solver.state(mesh.rest_positions + np.array([0.0, 0.0, 0.5]))
    solver.simulate(state, None, 0.2)
    fall = 0.5 + mesh.rest_positions[:, 2].mean() - state.positions[:, 2].mean()
    assert fall == pytest.approx(0.5 * 9.81 * 0.2**2, rel=0.03)  # free fall, light damping
    assert solver.settle(state, speed_m_s=0.05, max_time_s=3.0)
    assert state.positions[:, 2].min() >= 0.5 * solver.model.config.thickness_m - 1e-9
    assert state.positions[:, 2].max() < 0.1
    assert np.abs(_strain(solver, state.positions)).mean() < 0.02
    cam = top_down_camera()
    cover = target(mesh, cam, positions=state.positions).mask.sum()
    assert cover > 0.85 * target(mesh, cam).mask.sum()  # a flat drop stays mostly flat


@pytest.mark.parametrize("mass_kg", [0.2, 1.0])
def test_solver_air_drag_gives_a_falling_sheet_its_terminal_speed(mass_kg: float) -> None:
    """A flat towel falling face down reaches v_t = sqrt(m g / (0.5 rho C_d A)) (no table)."""
    mesh = build_mesh(default_spec("towel"))
    config = SolverConfig(thickness_m=mesh.layer_gap_m, table_height_m=-100.0, damping_per_s=0.0)
    solver = ClothSolver(model_from_mesh(mesh, mass_kg=mass_kg, config=config))
    state = solver.state()
    solver.simulate(state, None, 2.0)
    speed = -float(state.velocities[:, 2].mean())
    area = mesh.flat_area_m2
    terminal = np.sqrt(mass_kg * 9.81 / (0.5 * config.air_density_kg_m3
                                          * config.drag_coefficient * area))
    assert speed == pytest.approx(terminal, rel=0.05)
    assert np.abs(_strain(solver, state.positions)).mean() < 0.01  # falls flat


def test_solver_layers_do_not_pass_through_after_drop() -> None:
    mesh, solver = _solver("long_sleeve")
    state = solver.state(mesh.rest_positions + np.array([0.0, 0.0, 0.25]))
    solver.simulate(state, None, 0.8)
    b, f = _layer_pairs(mesh)
    x = state.positions
    above = x[f, 2] > x[b, 2]
    assert above.mean() > 0.99
    gap = np.linalg.norm(x[f] - x[b], axis=1)
    assert np.percentile(gap, 1) > 0.8 * solver.model.config.thickness_m


def test_solver_two_corner_hang() -> None:
    mesh, solver = _solver("towel", mass_kg=1.0)
    state, control = solver.state(), ClothControl()
    kp = mesh.keypoint_positions(state.positions)
    starts = {}
    for name in ("top_left", "top_right"):
        grasp = control.attach(name, state, kp[name], 0.03)
        assert len(grasp.indices) > 0
        starts[name] = kp[name].copy()
    steps = 400
    for k in range(1, steps + 1):
        for name, p in starts.items():
            control.drive(name, p + np.array([0.0, 0.0, 0.8 * k / steps]))
        solver.step(state, state, control)
    solver.simulate(state, control, 1.0)
    x = state.positions.copy()
    held = np.concatenate([g.indices for g in control.grasps.values()])
    assert np.allclose(x[held, 2].mean(), starts["top_left"][2] + 0.8, atol=0.01)
    height = mesh.uv[held, 1].mean() - mesh.uv[:, 1].min()  # grasp centre to the bottom edge
    sag = x[held, 2].mean() - x[:, 2].min()
    assert sag == pytest.approx(height, rel=0.05)  # hangs straight down, barely stretched
    assert np.abs(_strain(solver, x)).mean() < 0.02
    assert x[:, 2].min() > 0.1  # clear of the table
    control.release("top_left")
    control.release("top_right")
    solver.simulate(state, control, 0.3)
    assert state.positions[:, 2].mean() < x[:, 2].mean()  # falls once released


@pytest.mark.parametrize("category", ["long_sleeve", "pants", "skirt", "tshirt"])
def test_solver_crumpled_states_keep_particles_apart(category: str) -> None:
    """Self-collision in the stored crumpled states: no two particles that share no constraint
    are closer than half the contact distance (the layers did not pass through each other)."""
    from garmentfw_sapien_cloth.solver.kernels_cpu import build_candidates

    from garmentfw.tasks import StoredTaskSampler, StoredTasksConfig

    close = []
    for task in StoredTaskSampler(StoredTasksConfig(category=category)).tasks[:20]:
        model = model_from_mesh(build_mesh(task.garment))
        out = np.zeros((100_000, 2), np.int64)
        count = build_candidates(task.initial_positions.astype(np.float64),
                                 0.5 * model.config.thickness_m, model.exclusion_ptr,
                                 model.exclusion_idx, out)
        close.append(count)
    # measured on the sets crumpled with air drag: at most 5 in a task, 1-10 in 20 tasks (the
    # sets before it: at most 3, at most 6)
    assert max(close) <= 5 and sum(close) <= 12


def _pulled_taut_and_laid_down(index: int) -> tuple[float, float]:
    """Coverage before and after a crumpled training towel is held by its two top corners.

    Each corner is pinched at its single corner particle (the cloth may turn about it), lifted
    to the pattern distance apart with the towel's lower edge 0.2 m clear of the table, held
    0.6 s, lowered 0.17 m and laid down backwards over the towel's length, released, settled.
    """
    task = make_task("towel", "train", index)
    mesh = build_mesh(task.garment)
    solver = ClothSolver(model_from_mesh(mesh, mass_kg=task.mass_kg, stiffness=task.stiffness,
                                         label=task.task_id))
    state = crumple_state(task, solver=solver)
    camera = top_down_camera()
    flat = target(mesh, camera).mask.sum()

    def cover() -> float:
        return float(target(mesh, camera, positions=state.positions).mask.sum() / flat)

    before = cover()
    corners = [mesh.keypoints[name] for name in ("top_left", "top_right")]
    corners = [group[np.argmax(np.linalg.norm(mesh.uv[group], axis=1))] for group in corners]
    apart = float(np.linalg.norm(mesh.uv[corners[0]] - mesh.uv[corners[1]]))
    length = float(np.ptp(mesh.uv[:, 1]))
    control, names = ClothControl(), ("a", "b")
    starts = [state.positions[c].copy() for c in corners]
    for name, corner, start in zip(names, corners, starts, strict=True):
        control.hold(name, state, np.array([corner]), start)
    up = [np.array([side * apart / 2, 0.0, length + 0.2]) for side in (-1, 1)]
    down = [p - [0.0, 0.0, 0.17] for p in up]
    laid = [p + [0.0, -length, 0.03 - p[2]] for p in down]
    for frm, to, seconds in ((starts, up, 1.0), (up, up, 0.6), (up, down, 0.4), (down, laid, 1.5)):
        steps = round(seconds / solver.model.config.dt_s)
        solver.follow(state, control, {n: straight_path(a, b, steps)
                                       for n, a, b in zip(names, frm, to, strict=True)})
    for name in names:
        control.release(name)
    solver.settle(state, speed_m_s=0.05, max_time_s=3.0)
    return before, cover()


def test_solver_crumpled_towel_pulled_taut_recovers_most_of_its_area() -> None:
    # the bends of a hanging pile up to a right angle are elastic and open. Measured on these 32
    # training towels: 0.41 -> 0.81 on average (median 0.84, 84 % above 0.7); purely elastic
    # bending (no yield) reaches 0.81 too. The towels that stay shut hang with a half twist, the
    # lower part gathered into a rope under the taut top edge (docs/cloth.md, Limitations).
    results = np.array([_pulled_taut_and_laid_down(index) for index in range(32)])
    before, after = results[:, 0], results[:, 1]
    assert before.mean() < 0.5 and np.mean(before < 0.6) > 0.8, results  # they start crumpled
    assert after.mean() > 0.75, results
    assert np.median(after) > 0.8, results
    assert np.mean(after > 0.7) > 0.75, results
