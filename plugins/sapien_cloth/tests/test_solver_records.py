"""The kernel's arguments are five named records, built by name, every field read by the kernel."""

from __future__ import annotations

import ast
import inspect

import numpy as np
from garmentfw_sapien_cloth.solver import (
    ClothControl,
    ClothSolver,
    kernels_cpu,
    model_from_mesh,
    records,
    solver,
)
from garmentfw_sapien_cloth.solver.solver import straight_path

from garmentfw.garments import build_mesh, default_spec

RECORDS = (records.KernelModel, records.KernelState, records.KernelControl, records.KernelScratch,
           records.KernelParams)


def test_every_field_is_read_by_the_kernel_and_every_record_is_built_by_name():
    source = inspect.getsource(kernels_cpu.advance.py_func)
    assert inspect.signature(kernels_cpu.advance.py_func).parameters.keys() == {
        "state", "model", "control", "scratch", "params"}
    for record in RECORDS:
        for name in record._fields:
            assert f".{name}" in source, f"{record.__name__}.{name} is not read by advance"
    calls = [node for node in ast.walk(ast.parse(inspect.getsource(solver)))
             if isinstance(node, ast.Call) and getattr(node.func, "id", "") in {r.__name__ for r in RECORDS}]
    assert len(calls) == len(RECORDS)
    assert all(not call.args and {k.arg for k in call.keywords} == set(
        getattr(records, call.func.id)._fields) for call in calls)  # type: ignore[attr-defined]


def test_the_same_inputs_give_the_same_bits():
    def run():
        mesh = build_mesh(default_spec("long_sleeve"))
        cloth = ClothSolver(model_from_mesh(mesh, mass_kg=0.5, stiffness=0.9, label="records"))
        state, control = cloth.state(), ClothControl()
        start = state.positions[0].copy()
        control.attach("left", state, start, radius_m=0.03)
        cloth.follow(state, control, {"left": straight_path(start, start + [0.0, 0.0, 0.3], 120)})
        control.release("left")
        cloth.simulate(state, control, 0.2)
        return state.positions.copy(), state.velocities.copy(), cloth.picker_forces()

    first, second = run(), run()
    assert np.array_equal(first[0], second[0]) and np.array_equal(first[1], second[1])
    assert first[2].keys() == second[2].keys()
    assert np.isfinite(first[0]).all() and first[0][:, 2].max() > 0.05  # lifted, then falling
