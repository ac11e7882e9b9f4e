"""Physics of task initial states: crumple by a drop ("hard") or perturb the flat pose ("easy").

The parameters come from :attr:`garmentfw.types.TaskSpec.crumple` (see ``garmentfw.tasks``):

- hard: rotate the flat garment by ``rotation_rad`` about z, lift particle ``lift_particle`` at
  ``lift_speed_m_s`` until it is ``drop_height_m`` above the table, hold, release, settle, then
  centre on the table and translate by (``translate_x_m``, ``translate_y_m``).
- easy: rotate, pick particle ``lift_particle``, lift it by ``drop_height_m`` (small), drag it by
  (``drag_x_m``, ``drag_y_m``), release, settle, translate.
"""

from __future__ import annotations

import math

import numpy as np

from garmentfw.types import TaskSpec
from garmentfw_sapien_cloth.solver.model import ClothControl, ClothState, SolverConfig
from garmentfw_sapien_cloth.solver.solver import ClothSolver, model_from_mesh

__all__ = ["crumple", "crumple_state"]

GRASP_RADIUS_M = 0.025
"""Radius of the particle group lifted by the crumpling picker, metres."""
HOLD_S = 0.4
"""Time the lifted garment hangs before the drop, seconds."""
SETTLE_SPEED_M_S = 0.05
"""Rest threshold of the settling phase, m/s."""
SETTLE_MAX_S = 4.0
"""Longest settling phase, seconds."""


def _move(solver: ClothSolver, state: ClothState, control: ClothControl, goal: np.ndarray,
          speed_m_s: float) -> None:
    """Drive picker ``crumple`` in a straight line to ``goal`` at constant speed."""
    start = control.grasps["crumple"].target.copy()
    dt = solver.model.config.dt_s
    steps = max(1, math.ceil(np.linalg.norm(goal - start) / (speed_m_s * dt)))
    for k in range(1, steps + 1):
        control.drive("crumple", start + (goal - start) * (k / steps))
        solver.step(state, state, control)


def crumple_state(task: TaskSpec, *, config: SolverConfig | None = None,
                  solver: ClothSolver | None = None) -> ClothState:
    """Simulate the initial state of ``task`` and return the settled state.

    Args:
        task: The task (garment, mass, stiffness, difficulty and crumple parameters).
        config: Solver settings (defaults if None); ignored when ``solver`` is given.
        solver: A solver already built for this task's garment, mass and stiffness.

    """
    from garmentfw.garments import build_mesh

    p = dict(task.crumple)
    if solver is None:
        mesh = build_mesh(task.garment)
        solver = ClothSolver(model_from_mesh(mesh, mass_kg=task.mass_kg, stiffness=task.stiffness,
                                             config=config, label=task.task_id))
    rest = solver.model.rest_positions
    angle = float(p.get("rotation_rad", 0.0))
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    state = solver.state(rest @ rot.T)
    control = ClothControl()
    idx = int(p.get("lift_particle", 0)) % solver.model.particle_count
    point = state.positions[idx].copy()
    control.attach("crumple", state, point, GRASP_RADIUS_M)
    lift = float(p.get("drop_height_m", 0.0))
    if task.difficulty == "easy":
        up = point + [0.0, 0.0, lift]
        _move(solver, state, control, up, 0.5)
        drag = up + [float(p.get("drag_x_m", 0.0)), float(p.get("drag_y_m", 0.0)), 0.0]
        _move(solver, state, control, drag, 0.5)
        _move(solver, state, control, drag - [0.0, 0.0, 0.8 * lift], 0.5)
    else:
        _move(solver, state, control, point + [0.0, 0.0, lift - point[2]],
              float(p.get("lift_speed_m_s", 1.5)))
        solver.simulate(state, control, HOLD_S)
    control.release("crumple")
    solver.settle(state, speed_m_s=SETTLE_SPEED_M_S, max_time_s=SETTLE_MAX_S, min_time_s=0.3)
    # centre the settled garment on the table, then apply the task's translation
    centre = state.positions[:, :2].mean(axis=0)
    state.positions[:, 0] += float(p.get("translate_x_m", 0.0)) - centre[0]
    state.positions[:, 1] += float(p.get("translate_y_m", 0.0)) - centre[1]
    state.velocities[:] = 0.0
    return state


def crumple(task: TaskSpec, *, config: SolverConfig | None = None) -> np.ndarray:
    """The settled initial particle positions of ``task``: (N, 3) float32, metres.

    Returns ``task.initial_positions`` unchanged when the task already carries them.
    """
    if task.initial_positions is not None:
        return np.asarray(task.initial_positions, dtype=np.float32)
    return crumple_state(task, config=config).positions.astype(np.float32)
