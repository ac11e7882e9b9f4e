"""Physics of task initial states: crumple by a drop ("hard") or perturb the flat pose ("easy").

The parameters are the task's crumple record (:attr:`garmentfw.types.TaskSpec.crumple`, drawn by
``garmentfw.tasks``); what is done depends on the record's type:

- :class:`~garmentfw.types.CrumpleDrop`: rotate the flat garment by ``rotation_rad`` about z,
  lift the particles around ``lift_particle`` at ``DROP_LIFT_SPEED_M_S`` until they are
  ``drop_height_m`` above the table, hold, release, settle.
- :class:`~garmentfw.types.CrumpleDrag`: rotate, pick the particles around ``lift_particle``,
  lift them by ``lift_m``, drag them by (``drag_x_m``, ``drag_y_m``), lower them by
  ``DRAG_LOWER_FRACTION`` of the lift, release, settle.
- None: settle the flat garment.

Then the garment is centred on the table and translated by (``translate_x_m``, ``translate_y_m``).
"""

from __future__ import annotations

import math
from typing import assert_never

import numpy as np

from garmentfw.types import CrumpleDrag, CrumpleDrop, TaskSpec
from garmentfw_sapien_cloth.solver.model import ClothControl, ClothState, SolverConfig
from garmentfw_sapien_cloth.solver.solver import ClothSolver, model_from_mesh, straight_path

__all__ = ["crumple", "crumple_state"]

GRASP_RADIUS_M = 0.025
"""Radius of the particle group lifted by the crumpling picker, metres."""
HOLD_S = 0.4
"""Time the lifted garment hangs before the drop, seconds."""
DROP_LIFT_SPEED_M_S = 1.5
"""Speed of the lift before a drop, m/s."""
DRAG_SPEED_M_S = 0.5
"""Speed of the picker's lift, drag and lowering in a pick-and-drag, m/s."""
DRAG_LOWER_FRACTION = 0.8
"""Part of the lift the picker comes down again before it lets go of a dragged garment."""
SETTLE_SPEED_M_S = 0.05
"""Rest threshold of the settling phase, m/s."""
SETTLE_MAX_S = 4.0
"""Longest settling phase, seconds."""
_PICKER = "crumple"
"""Name of the crumpling picker in the solver's control."""


def _move(solver: ClothSolver, state: ClothState, control: ClothControl, goal: np.ndarray,
          speed_m_s: float) -> None:
    """Drive the crumpling picker in a straight line to ``goal`` at constant speed."""
    start = control.grasps[_PICKER].target.copy()
    dt = solver.model.config.dt_s
    steps = max(1, math.ceil(np.linalg.norm(goal - start) / (speed_m_s * dt)))
    solver.follow(state, control, {_PICKER: straight_path(start, goal, steps)})


def _drop(solver: ClothSolver, state: ClothState, control: ClothControl, point: np.ndarray,
          drop: CrumpleDrop) -> None:
    """Lift the grasped ``point`` to ``drop_height_m`` above the table and let it hang."""
    _move(solver, state, control, point + [0.0, 0.0, drop.drop_height_m - point[2]],
          DROP_LIFT_SPEED_M_S)
    solver.simulate(state, control, HOLD_S)


def _drag(solver: ClothSolver, state: ClothState, control: ClothControl, point: np.ndarray,
          drag: CrumpleDrag) -> None:
    """Lift the grasped ``point`` by ``lift_m``, drag it and lower it most of the way again."""
    up = point + [0.0, 0.0, drag.lift_m]
    _move(solver, state, control, up, DRAG_SPEED_M_S)
    dragged = up + [drag.drag_x_m, drag.drag_y_m, 0.0]
    _move(solver, state, control, dragged, DRAG_SPEED_M_S)
    _move(solver, state, control, dragged - [0.0, 0.0, DRAG_LOWER_FRACTION * drag.lift_m],
          DRAG_SPEED_M_S)


def crumple_state(task: TaskSpec, *, config: SolverConfig | None = None,
                  solver: ClothSolver | None = None) -> ClothState:
    """Simulate the initial state of ``task`` and return the settled state.

    Args:
        task: The task (garment, mass, stiffness and crumple record).
        config: Solver settings (defaults if None); ignored when ``solver`` is given.
        solver: A solver already built for this task's garment, mass and stiffness.

    """
    from garmentfw.garments import build_mesh

    if solver is None:
        mesh = build_mesh(task.garment)
        solver = ClothSolver(model_from_mesh(mesh, mass_kg=task.mass_kg, stiffness=task.stiffness,
                                             config=config, label=task.task_id))
    plan = task.crumple
    rest = solver.model.rest_positions
    angle = 0.0 if plan is None else plan.rotation_rad
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    state = solver.state(rest @ rot.T)
    if plan is not None:
        control = ClothControl()
        point = state.positions[plan.lift_particle % solver.model.particle_count].copy()
        control.attach(_PICKER, state, point, GRASP_RADIUS_M)
        match plan:  # exhaustive over garmentfw.types.Crumple (the type checker says so)
            case CrumpleDrop():
                _drop(solver, state, control, point, plan)
            case CrumpleDrag():
                _drag(solver, state, control, point, plan)
            case _:
                assert_never(plan)
        control.release(_PICKER)
    solver.settle(state, speed_m_s=SETTLE_SPEED_M_S, max_time_s=SETTLE_MAX_S, min_time_s=0.3)
    # centre the settled garment on the table, then apply the task's translation
    shift = (0.0, 0.0) if plan is None else (plan.translate_x_m, plan.translate_y_m)
    centre = state.positions[:, :2].mean(axis=0)
    state.positions[:, 0] += shift[0] - centre[0]
    state.positions[:, 1] += shift[1] - centre[1]
    state.velocities[:] = 0.0
    return state


def crumple(task: TaskSpec, *, config: SolverConfig | None = None) -> np.ndarray:
    """The settled initial particle positions of ``task``: (N, 3) float32, metres.

    Returns ``task.initial_positions`` unchanged when the task already carries them.
    """
    if task.initial_positions is not None:
        return np.asarray(task.initial_positions, dtype=np.float32)
    return crumple_state(task, config=config).positions.astype(np.float32)
