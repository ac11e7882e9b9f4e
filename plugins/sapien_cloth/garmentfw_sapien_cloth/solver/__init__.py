"""The cloth solver: small-steps XPBD with numba kernels on the CPU.

Newton-style data flow: a static :class:`ClothModel` (built once per garment), a changing
:class:`ClothState` and a :class:`ClothControl` (the grasps)::

    from garmentfw.garments import build_mesh, default_spec
    from garmentfw_sapien_cloth.solver import ClothControl, ClothSolver, model_from_mesh

    mesh = build_mesh(default_spec("long_sleeve"))
    solver = ClothSolver(model_from_mesh(mesh, mass_kg=0.5, stiffness=0.9, label="demo"))
    state, control = solver.state(), ClothControl()
    control.attach("left", state, state.positions[0], radius_m=0.03)
    control.drive("left", state.positions[0] + [0, 0, 0.3])   # picker target, metres
    solver.simulate(state, control, 0.5)                       # or solver.step(s_in, s_out, control)
    control.release("left")
    solver.settle(state, speed_m_s=0.05)
    settled = crumple(task)                                   # (N, 3) crumpled initial state

Units: metres, seconds, kilograms. Table top at z = 0.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

# Lazy facade: importing the package (e.g. for a submodule such as ``testsets``' --help) must
# not compile or load the numba kernels.
_EXPORTS = {
    "MASS_RANGE_KG": ".model",
    "ClothControl": ".model",
    "ClothModel": ".model",
    "ClothState": ".model",
    "Grasp": ".model",
    "SolverConfig": ".model",
    "build_model": ".model",
    "ClothSolver": ".solver",
    "model_from_mesh": ".solver",
    "straight_path": ".solver",
    "crumple": ".crumpling",
    "crumple_state": ".crumpling",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
