"""Self-collision candidate list: complete, sorted, and without effect on the results."""

from __future__ import annotations

import math

import numpy as np
from garmentfw_sapien_cloth.solver import ClothSolver, SolverConfig, model_from_mesh
from garmentfw_sapien_cloth.solver.kernels_cpu import build_candidates

from garmentfw.garments import build_mesh, default_spec


def _tilted_drop(rest: np.ndarray, height_m: float) -> np.ndarray:
    a = math.radians(30.0)
    rot = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    pos = rest @ rot.T
    pos[:, 2] += height_m - pos[:, 2].min()
    return pos


def test_solver_candidates_match_brute_force_sorted() -> None:
    """The grid finds exactly the pairs within the radius that share no short constraint,
    sorted by (i, j), also in a huge box (coarsened grid) and when ``out`` is too small."""
    rng = np.random.default_rng(3)
    mesh = build_mesh(default_spec("towel"))
    model = model_from_mesh(mesh)
    x = mesh.rest_positions.astype(np.float64) + rng.normal(0.0, 0.006, mesh.rest_positions.shape)
    x[0] += [5.0, -3.0, 2.0]  # one far particle: a box far too big for a dense grid
    radius = 0.025
    d = np.linalg.norm(x[:, None] - x[None], axis=2)
    i, j = np.nonzero(np.triu(d < radius, k=1))
    excluded = {(a, int(b)) for a in range(len(x))
                for b in model.exclusion_idx[model.exclusion_ptr[a]:model.exclusion_ptr[a + 1]]}
    want = [(int(a), int(b)) for a, b in zip(i, j, strict=True) if (a, b) not in excluded]
    out = np.zeros((4 * len(x), 2), np.int64)
    count = build_candidates(x, radius, model.exclusion_ptr, model.exclusion_idx, out)
    assert len(want) > 500
    assert count == len(want)
    assert [tuple(p) for p in out[:count].tolist()] == want  # the same pairs, in (i, j) order
    small = np.zeros((100, 2), np.int64)
    assert build_candidates(x, radius, model.exclusion_ptr, model.exclusion_idx, small) < -100


def test_solver_results_do_not_depend_on_the_margin() -> None:
    """The long sleeve dropped tilted onto the table (its layers press together) ends bitwise
    identical for candidate-list margins of 5 mm, 12 mm and 30 mm (the last overflows the
    initial list), while the wider margins rebuild the list less often."""
    mesh = build_mesh(default_spec("long_sleeve"))
    start = _tilted_drop(mesh.rest_positions.astype(np.float64), 0.1)

    def drop(**overrides: object) -> tuple[np.ndarray, int]:
        cfg = SolverConfig(thickness_m=mesh.layer_gap_m, **overrides)
        solver = ClothSolver(model_from_mesh(mesh, config=cfg))
        state = solver.state(start)
        solver.simulate(state, None, 0.4)
        return state.positions, solver.candidate_builds

    runs = [drop(collision_margin_m=m) for m in (0.005, 0.012, 0.03)]
    assert np.array_equal(runs[0][0], runs[1][0])
    assert np.array_equal(runs[0][0], runs[2][0])
    assert runs[0][1] > runs[1][1] > runs[2][1] >= 1
    free, _ = drop(self_collision=False)  # the contacts did act in this scene
    assert np.abs(free - runs[0][0]).max() > 1e-3
