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

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw_sapien_cloth.solver.crumpling import crumple as crumple
    from garmentfw_sapien_cloth.solver.crumpling import crumple_state as crumple_state
    from garmentfw_sapien_cloth.solver.model import MASS_RANGE_KG as MASS_RANGE_KG
    from garmentfw_sapien_cloth.solver.model import ClothControl as ClothControl
    from garmentfw_sapien_cloth.solver.model import ClothModel as ClothModel
    from garmentfw_sapien_cloth.solver.model import ClothState as ClothState
    from garmentfw_sapien_cloth.solver.model import Grasp as Grasp
    from garmentfw_sapien_cloth.solver.model import SolverConfig as SolverConfig
    from garmentfw_sapien_cloth.solver.model import build_model as build_model
    from garmentfw_sapien_cloth.solver.solver import ClothSolver as ClothSolver
    from garmentfw_sapien_cloth.solver.solver import model_from_mesh as model_from_mesh
    from garmentfw_sapien_cloth.solver.solver import straight_path as straight_path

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
