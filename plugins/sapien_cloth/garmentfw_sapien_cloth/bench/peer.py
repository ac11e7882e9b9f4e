"""Newton (``newton`` 1.8, Warp CPU backend) as the peer cloth simulator for benchmarks.

Builds the same mesh, mass and timestep in Newton's XPBD or VBD solver, with kinematic grasps
(inverse mass 0, positions written each substep) mirroring :class:`ClothControl`.

Newton is the plugin's optional ``bench`` extra: :func:`require_newton` says in one line how to
install it when it is missing.
"""

from __future__ import annotations

import importlib.metadata
import importlib.util
import re
import sys

import numpy as np

from garmentfw.errors import GarmentfwError

__all__ = ["NewtonCloth", "require_newton"]

_DISTRIBUTION = "garmentfw-sapien-cloth"


def _bench_requirements() -> list[str]:
    """The ``bench`` extra's requirements as installed metadata declares them (``newton==1.8.0``)."""
    try:
        declared = importlib.metadata.requires(_DISTRIBUTION) or []
    except importlib.metadata.PackageNotFoundError:
        declared = []
    extra = re.compile(r"""extra\s*==\s*['"]bench['"]""")
    return [r.split(";")[0].strip() for r in declared if extra.search(r)] or ["newton"]


def require_newton(*, purpose: str = "the Newton peer",
                   alternative: str = "pass --no-peer to time our solver alone") -> None:
    """Raise a one-line error naming the pip command when Newton or Warp is not installed.

    Args:
        purpose: What needs Newton, as the message starts.
        alternative: What else the user can do (empty: nothing).

    Raises:
        GarmentfwError: ``newton`` or ``warp`` cannot be imported.

    """
    missing = [name for name in ("newton", "warp") if importlib.util.find_spec(name) is None]
    if not missing:
        return
    needs = " ".join(f"'{r}'" for r in _bench_requirements())
    other = f", or {alternative}" if alternative else ""
    raise GarmentfwError(
        f"{purpose} needs {' and '.join(missing)} (the bench extra of {_DISTRIBUTION}), not "
        f"installed: run `{sys.executable} -m pip install {needs}` (`make bench` installs it)"
        f"{other}")


class NewtonCloth:
    """One garment in a Newton model on the CPU, with a ground plane at z = 0."""

    def __init__(self, rest: np.ndarray, triangles: np.ndarray, positions: np.ndarray, *,
                 mass_kg: float, dt_s: float, solver: str = "xpbd", iterations: int = 1,
                 radius_m: float = 0.006, self_contact: bool = True) -> None:
        """Build the Newton model, solver and states.

        Args:
            rest: (N, 3) rest positions, metres (the rest shape).
            triangles: (M, 3) triangles.
            positions: (N, 3) initial positions, metres.
            mass_kg: Total mass, kilograms (uniform area density).
            dt_s: Substep, seconds.
            solver: ``xpbd`` or ``vbd``.
            iterations: Solver iterations per substep.
            radius_m: Particle radius (contact distance is twice it), metres.
            self_contact: Particle self-contact (XPBD: particle-particle; VBD: its self-contact).

        """
        require_newton()
        import warp as wp

        wp.config.quiet = True
        import newton

        wp.set_device("cpu")
        self._wp, self._newton = wp, newton
        tri = np.asarray(triangles, np.int64)
        area = 0.5 * np.linalg.norm(np.cross(rest[tri[:, 1]] - rest[tri[:, 0]],
                                             rest[tri[:, 2]] - rest[tri[:, 0]]), axis=1).sum()
        builder = newton.ModelBuilder()
        builder.add_ground_plane()
        common = dict(pos=wp.vec3(0.0, 0.0, 0.0), rot=wp.quat_identity(), scale=1.0,
                      vel=wp.vec3(0.0, 0.0, 0.0), vertices=[wp.vec3(*p) for p in rest],
                      indices=tri.reshape(-1).tolist(), density=mass_kg / area,
                      particle_radius=radius_m)
        if solver == "xpbd":
            builder.add_cloth_mesh(**common, add_springs=True, spring_ke=1.0e6, spring_kd=0.0,
                                   edge_ke=0.05, edge_kd=0.0)
        else:
            builder.add_cloth_mesh(**common, tri_ke=5.0e4, tri_ka=5.0e4, tri_kd=1.0e-5,
                                   edge_ke=0.05, edge_kd=1.0e-4)
            builder.color(include_bending=True)
        model = builder.finalize(device="cpu")
        model.soft_contact_mu = 0.6
        self.model = model
        if solver == "xpbd":
            if not self_contact:
                model.particle_grid = None
            self.solver = newton.solvers.SolverXPBD(model, iterations=iterations)
        else:
            self.solver = newton.solvers.SolverVBD(
                model, iterations=iterations, particle_enable_self_contact=self_contact,
                particle_self_contact_radius=radius_m, particle_self_contact_margin=2 * radius_m)
        self.state_0, self.state_1 = model.state(), model.state()
        self.state_0.particle_q.assign(np.asarray(positions, np.float32))
        self.control = model.control()
        self.pipeline = newton.CollisionPipeline(model)
        self.contacts = self.pipeline.contacts()
        self.dt = dt_s
        self._inv_mass = model.particle_inv_mass.numpy().copy()
        self._held: np.ndarray = np.zeros(0, np.int64)

    def hold(self, indices: np.ndarray) -> None:
        """Make ``indices`` kinematic (all others dynamic again)."""
        inv = self._inv_mass.copy()
        inv[np.asarray(indices, np.int64)] = 0.0
        self.model.particle_inv_mass.assign(inv)
        self._held = np.asarray(indices, np.int64)

    def step(self, held_positions: np.ndarray | None = None) -> None:
        """One substep; held particles are placed at ``held_positions`` (K, 3) first."""
        if held_positions is not None and len(self._held):
            q = self.state_0.particle_q.numpy()
            q[self._held] = held_positions
            self.state_0.particle_q.assign(q)
            qd = self.state_0.particle_qd.numpy()
            qd[self._held] = 0.0
            self.state_0.particle_qd.assign(qd)
        self.state_0.clear_forces()
        self.pipeline.collide(self.state_0, self.contacts)
        self.solver.step(self.state_0, self.state_1, self.control, self.contacts, self.dt)
        self.state_0, self.state_1 = self.state_1, self.state_0
        if held_positions is not None and len(self._held):  # keep them exactly on the picker
            q = self.state_0.particle_q.numpy()
            q[self._held] = held_positions
            self.state_0.particle_q.assign(q)

    def positions(self) -> np.ndarray:
        """(N, 3) float64 positions, metres."""
        return self.state_0.particle_q.numpy().astype(np.float64)
