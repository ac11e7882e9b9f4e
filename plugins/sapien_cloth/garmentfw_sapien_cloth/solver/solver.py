"""The XPBD cloth solver: ``solver.step(state_in, state_out, control, dt)``."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING

import numpy as np

from garmentfw.errors import SimulationError
from garmentfw.timing import add as add_time
from garmentfw_sapien_cloth.solver import kernels_cpu as _k
from garmentfw_sapien_cloth.solver.model import (
    ClothControl,
    ClothModel,
    ClothState,
    SolverConfig,
    build_model,
)
from garmentfw_sapien_cloth.solver.records import (
    KernelControl,
    KernelModel,
    KernelParams,
    KernelScratch,
    KernelState,
)

if TYPE_CHECKING:
    from garmentfw.garments import GarmentMesh

__all__ = ["ClothSolver", "model_from_mesh", "straight_path"]

_NO_GRASP = ClothControl()


def model_from_mesh(
    mesh: GarmentMesh,
    *,
    mass_kg: float = 0.5,
    stiffness: float = 0.9,
    config: SolverConfig | None = None,
    label: str = "",
) -> ClothModel:
    """:func:`build_model` for a :class:`garmentfw.garments.GarmentMesh` (its flat pose is rest)."""
    cfg = config or SolverConfig(thickness_m=mesh.layer_gap_m)
    return build_model(mesh.rest_positions, mesh.triangles, mass_kg=mass_kg, stiffness=stiffness,
                       layer=mesh.layer, config=cfg, label=label or mesh.spec.shape_id)


class ClothSolver:
    """Small-steps XPBD (Macklin et al. 2019) on the CPU with numba kernels.

    Per substep: integrate gravity and damping, hold grasped particles at their picker targets,
    one Gauss-Seidel sweep over stretch, shear and bending distance constraints, self-collision on
    a Verlet list of candidate pairs (spatial hash at the positions the contact pass sees,
    rebuilt when two particles together may have closed by the margin), then table contact
    with friction. Velocities come from the position change.
    """

    def __init__(self, model: ClothModel) -> None:
        """Prepare work buffers for ``model``."""
        self.model = model
        cfg = model.config
        n = model.particle_count
        self._x_prev = np.zeros((n, 3))
        self._w = np.zeros(n)
        self._lam = np.zeros(len(model.pairs))
        self._cand = np.zeros((max(64, 8 * n), 2), np.int64)
        self._raw = np.zeros_like(self._cand)  # scratch twin of the candidate list
        self._cand_state = np.zeros(4, np.int64)  # [built, count, unused, builds]
        self._anchor = np.zeros((n, 3))  # positions the candidate list was built at
        self._work = np.zeros(_k.scratch_size(n), np.int64)  # scratch of the list builds
        self._xs = np.zeros((n, 3))
        self._radius = cfg.thickness_m + cfg.collision_margin_m
        self._decay = math.exp(-cfg.damping_per_s * cfg.dt_s)
        self._holder = np.full(n, -1, np.int64)  # picker index of each held particle, or -1
        self._drag = 0.5 * cfg.air_density_kg_m3 * cfg.drag_coefficient
        self._forces: dict[str, np.ndarray] = {}
        self._kernel_model = KernelModel(
            inv_mass=model.inv_mass, pairs=model.pairs, rest_length=model.rest_length,
            yield_length=model.yield_length, compliance=model.compliance,
            crease_compliance=model.crease_compliance, exclusion_ptr=model.exclusion_ptr,
            exclusion_idx=model.exclusion_idx, triangles=model.triangles, drag_share=model.drag_share)

    def picker_forces(self) -> dict[str, np.ndarray]:
        """Picker name -> (3,) force the cloth exerts on it, newtons, over the last run.

        The mean over the substeps of the last ``step``, ``simulate``, ``follow`` or
        ``settle`` chunk: the reaction to the corrections that the held particles impose on
        their free neighbours (constraints and contacts) plus the weight of the held
        particles themselves, as a wrist force sensor would read it (low-passed over that
        chunk, 1/30 s for the simulator's moves).
        """
        return {name: f.copy() for name, f in self._forces.items()}

    @property
    def candidate_count(self) -> int:
        """Current number of self-collision candidate pairs."""
        return int(self._cand_state[1])

    @property
    def candidate_builds(self) -> int:
        """How many times the self-collision candidate list was built so far."""
        return int(self._cand_state[3])

    def state(self, positions: np.ndarray | None = None) -> ClothState:
        """A state at rest at ``positions`` (N, 3) metres, the rest pose by default."""
        pos = self.model.rest_positions if positions is None else positions
        pos = np.array(pos, dtype=np.float64, copy=True)
        if pos.shape != self.model.rest_positions.shape:
            raise SimulationError(f"positions {pos.shape} do not match the model "
                                  f"{self.model.rest_positions.shape}")
        return ClothState(pos, np.zeros_like(pos))

    def step(self, state_in: ClothState, state_out: ClothState, control: ClothControl | None,
             dt: float | None = None) -> None:
        """Advance ``state_in`` by one substep into ``state_out`` (may be the same object).

        Args:
            state_in: State at time t.
            state_out: Receives the state at t + dt.
            control: Active grasps (None: none).
            dt: Substep length, seconds (``config.dt_s`` if None).

        Raises:
            SimulationError: NaN or a particle faster than ``config.max_speed_m_s`` (names the
                model label, i.e. the task, and the step).

        """
        if state_out is not state_in:
            np.copyto(state_out.positions, state_in.positions)
            np.copyto(state_out.velocities, state_in.velocities)
            state_out.time_s, state_out.step_count = state_in.time_s, state_in.step_count
        self._run(state_out, control, None, 1, dt)

    def simulate(self, state: ClothState, control: ClothControl | None, duration_s: float) -> None:
        """Advance ``state`` in place by ``duration_s`` seconds of whole substeps (grasps held)."""
        self._run(state, control, None, max(0, round(duration_s / self.model.config.dt_s)))

    def follow(self, state: ClothState, control: ClothControl,
               paths: Mapping[str, np.ndarray]) -> None:
        """Advance ``state`` in place by one substep per row of the pickers' paths.

        Args:
            state: Advanced in place.
            control: Its grasps; picker ``name`` is at ``paths[name][k]`` during substep k and
                stays at the last row afterwards; pickers without a path stay where they are.
            paths: Picker name -> (S, 3) positions, metres (all the same length S).

        """
        names, targets, *_ = control.arrays()
        lengths = {len(p) for p in paths.values()}
        if len(lengths) > 1:
            raise ValueError(f"picker paths of different lengths {sorted(lengths)}")
        steps = lengths.pop() if lengths else 0
        if steps == 0:
            return
        path = np.repeat(targets[None], steps, axis=0)
        for name, points in paths.items():
            if name in names:
                path[:, names.index(name)] = points
        self._run(state, control, path, steps)
        for name, points in paths.items():
            if name in control.grasps:
                control.drive(name, points[-1])

    def _run(self, state: ClothState, control: ClothControl | None, path: np.ndarray | None,
             steps: int, dt: float | None = None) -> None:
        if steps <= 0:
            return
        cfg = self.model.config
        h = cfg.dt_s if dt is None else float(dt)
        names, targets, idx, off, picker = (control or _NO_GRASP).arrays()
        if path is None:
            path = np.broadcast_to(targets[None], (steps, len(names), 3))
        self._holder[idx] = picker
        force = np.zeros((len(names), 3))
        builds, started = int(self._cand_state[3]), time.perf_counter()
        done, vmax, self._cand, self._raw = _k.advance(
            KernelState(positions=state.positions, velocities=state.velocities), self._kernel_model,
            KernelControl(grasp_idx=idx, grasp_offset=off, grasp_picker=picker,
                          picker_path=np.ascontiguousarray(path, dtype=np.float64), holder=self._holder,
                          picker_force=force),
            KernelScratch(x_prev=self._x_prev, w=self._w, lam=self._lam, cand=self._cand, raw=self._raw,
                          work=self._work, xs=self._xs, cand_state=self._cand_state, anchor=self._anchor),
            KernelParams(
                dt=h, gravity=cfg.gravity_m_s2,
                decay=self._decay if dt is None else math.exp(-cfg.damping_per_s * h),
                iterations=cfg.iterations, table_z=cfg.table_height_m + 0.5 * cfg.thickness_m,
                table_mu=cfg.table_friction, self_d=cfg.thickness_m, self_mu=cfg.self_friction,
                self_collision=cfg.self_collision, max_speed=cfg.max_speed_m_s, radius=self._radius,
                margin=cfg.collision_margin_m, drag=self._drag))
        add_time("solver", time.perf_counter() - started)
        add_time("substeps", 0.0, done)  # counts only: substeps and candidate-list builds
        add_time("builds", 0.0, int(self._cand_state[3]) - builds)
        self._holder[idx] = -1
        held_weight = np.zeros((len(names), 3))
        if len(idx):
            np.add.at(held_weight[:, 2], picker, -cfg.gravity_m_s2 / self.model.inv_mass[idx])
        self._forces = {name: force[k] / max(done, 1) - held_weight[k]
                        for k, name in enumerate(names)}
        for _ in range(done):  # the same sum as stepping one substep at a time
            state.time_s += h
        state.step_count += done
        if done < steps or not vmax <= cfg.max_speed_m_s:
            raise SimulationError(
                f"cloth simulation of {self.model.label or 'unnamed cloth'} diverged at step "
                f"{state.step_count} (t={state.time_s:.4f} s): max particle speed "
                f"{vmax:.3g} m/s; lower dt_s, raise compliance or check grasp targets")

    def settle(self, state: ClothState, control: ClothControl | None = None, *,
               speed_m_s: float = 0.05, max_time_s: float = 3.0, min_time_s: float = 0.05,
               frame_interval_s: float | None = None,
               on_frame: Callable[[], None] | None = None) -> bool:
        """Simulate until the largest particle speed drops below ``speed_m_s``.

        The speed is tested every 20 ms of simulated time once ``min_time_s`` has passed.

        Args:
            state: Advanced in place.
            control: Grasps held where they are meanwhile (None: none).
            speed_m_s: Rest threshold, m/s.
            max_time_s: Longest settling, seconds (whole substeps).
            min_time_s: Simulated time before the first rest test, seconds.
            frame_interval_s: Also end a kernel call at every multiple of this interval
                (``picker_forces`` then averages over one frame), seconds; None: only at the
                rest tests.
            on_frame: Called at every frame interval (before that instant's rest test).

        Returns:
            True when the cloth came to rest before ``max_time_s`` seconds.

        """
        dt = self.model.config.dt_s
        check = max(1, round(0.02 / dt))  # test for rest every 20 ms
        frame = 0 if frame_interval_s is None else max(1, round(frame_interval_s / dt))
        steps = round(max_time_s / dt)
        k = 0
        while k < steps:  # one kernel call up to the next rest test or frame
            end = min(steps, (k // check + 1) * check)
            if frame:
                end = min(end, (k // frame + 1) * frame)
            self._run(state, control, None, end - k)
            k = end
            if frame and on_frame is not None and k % frame == 0:
                on_frame()
            if k % check == 0 and k * dt >= min_time_s and state.max_speed() < speed_m_s:
                return True
        return False


def straight_path(start: np.ndarray, end: np.ndarray, steps: int) -> np.ndarray:
    """(steps, 3) picker positions from ``start`` (excluded) to ``end`` (the last row), metres.

    Evenly spaced along the straight line: row k is ``start + (k + 1) / steps * (end - start)``
    (the last row is ``end`` up to rounding); for :meth:`ClothSolver.follow`, one row per
    substep. The simulator's moves and the crumpling picker both follow such paths.
    """
    fraction = np.arange(1, steps + 1) / steps
    return start + fraction[:, None] * (end - start)
