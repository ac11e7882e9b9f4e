"""The static cloth model (built once per garment) and the changing state and control."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from garmentfw.errors import SimulationError
from garmentfw_sapien_cloth.solver.kernels_cpu import color_constraints

__all__ = ["ClothControl", "ClothModel", "ClothState", "Grasp", "SolverConfig", "build_model"]

MASS_RANGE_KG = (0.2, 2.0)
"""Supported total garment mass, kilograms."""


@dataclass
class SolverConfig:
    """Numerical and material settings of the XPBD cloth solver (SI units).

    The stored crumpled test sets were produced with the defaults: changing ``dt_s``,
    ``damping_per_s`` or the bending settings changes the task distribution.
    """

    dt_s: float = 1.0 / 600.0
    """Substep length, seconds, > 0; the default is stable over the whole mass (0.2-2.0 kg)
    and stiffness (0-1) range."""
    iterations: int = 1
    """Gauss-Seidel constraint sweeps per substep, >= 1 (small-steps XPBD: one)."""
    gravity_m_s2: float = -9.81
    """Gravity along z, metres per second squared (negative: down)."""
    damping_per_s: float = 0.5
    """Linear velocity damping rate, 1/s, >= 0 (velocity decays as exp(-rate * t))."""
    stretch_compliance: float = 1e-8
    """XPBD compliance of the structural edges, m/N, >= 0 (1e-8: practically inextensible)."""
    shear_compliance: float = 1e-6
    """XPBD compliance of the shear edges (the longest edge of each triangle), m/N, >= 0."""
    bend_compliance_soft: float = 1.0
    """Bending compliance at stiffness 0, m/N, > 0."""
    bend_compliance_stiff: float = 0.05
    """Bending compliance at stiffness 1, m/N, > 0 (log-interpolated in between)."""
    bend_yield_ratio: float = 0.7
    """Fraction of its rest distance, in [0, 1), below which a bending pair yields into a
    crease (0.7: a hinge folded past about 90 degrees); 0 never yields."""
    bend_crease_compliance: float = math.inf
    """Compliance of a yielded bending pair, m/N, > 0: its pull back towards flat (inf: a
    crease does not resist)."""
    air_density_kg_m3: float = 1.2
    """Density of the still air around the cloth, kg/m^3, >= 0 (1.2: room conditions; 0:
    vacuum)."""
    drag_coefficient: float = 2.0
    """Pressure drag coefficient of the cloth moving along its normal, dimensionless, >= 0:
    about 1.2 for a flat plate and 1.4-2.3 for a cup opening into the flow (a billowing sheet,
    a parachute canopy); both layers of a garment together count as one sheet."""
    thickness_m: float = 0.015
    """Self-collision distance between particles, metres, > 0 (equal to the garment layer
    gap); above half a mesh cell's diagonal (0.0141 m at 0.02 m), so that no particle of
    another layer passes through the hollow at a cell's centre."""
    self_collision: bool = True
    """Particle-particle self-collision (spatial hash) on or off."""
    self_friction: float = 0.45
    """Cloth-on-cloth friction coefficient, dimensionless, >= 0 (woven cotton on cotton:
    about 0.4-0.6)."""
    table_friction: float = 0.6
    """Cloth-on-table friction coefficient, dimensionless, >= 0."""
    table_height_m: float = 0.0
    """Table top height, metres; particles stay ``thickness_m / 2`` above it."""
    collision_margin_m: float = 0.012
    """Skin of the candidate-pair list, metres, > 0: pairs within thickness + margin are
    listed, and the list is rebuilt once two particles may together have closed by the margin.
    A speed setting: the results depend on it only through the rare pair that the contact pass
    itself pushes into contact from beyond the margin."""
    max_speed_m_s: float = 60.0
    """Particle speed, m/s, > 0, above which the simulation counts as diverged
    (SimulationError)."""


@dataclass(frozen=True, eq=False)
class ClothModel:
    """Static description of one cloth: masses, constraints, collision exclusions.

    Build it with :func:`build_model`; it never changes while simulating.
    """

    rest_positions: np.ndarray
    """(N, 3) float64 rest positions, metres."""
    inv_mass: np.ndarray
    """(N,) float64 inverse particle masses, 1/kg."""
    pairs: np.ndarray
    """(C, 2) int32 particle pairs of the distance constraints (stretch, shear, bending)."""
    rest_length: np.ndarray
    """(C,) float64 rest lengths, metres."""
    yield_length: np.ndarray
    """(C,) float64 length below which a constraint takes ``crease_compliance``, metres
    (bending pairs: ``bend_yield_ratio`` x rest; 0 for the edges)."""
    compliance: np.ndarray
    """(C,) float64 XPBD compliance, m/N, >= 0."""
    crease_compliance: np.ndarray
    """(C,) float64 compliance below ``yield_length``, m/N (inf: inactive there)."""
    kind: np.ndarray
    """(C,) int8 constraint kind: 0 stretch, 1 shear, 2 bending."""
    exclusion_ptr: np.ndarray
    """(N+1,) int64 CSR offsets of the particles exempt from self-collision with each particle."""
    exclusion_idx: np.ndarray
    """CSR column indices (particles sharing a constraint shorter than 1.2 thickness)."""
    triangles: np.ndarray
    """(M, 3) int32 triangles (for rendering, area and air drag)."""
    drag_share: np.ndarray
    """(M,) float64 share of each triangle in the air drag of its patch of garment: 1 for a
    single sheet, 1/2 for each of the two layers of a garment (stacked, they are one plate)."""
    mass_kg: float
    """Total mass, kilograms, in [0.2, 2.0]."""
    stiffness: float
    """Dimensionless bending stiffness in [0, 1]."""
    config: SolverConfig
    """Settings the model was built with."""
    label: str = ""
    """Name used in error messages (e.g. the task id)."""

    @property
    def particle_count(self) -> int:
        """Number of particles N."""
        return int(self.rest_positions.shape[0])


@dataclass
class ClothState:
    """Changing state: positions and velocities (float64), and the simulated time."""

    positions: np.ndarray
    """(N, 3) positions, metres."""
    velocities: np.ndarray
    """(N, 3) velocities, m/s."""
    time_s: float = 0.0
    """Simulated time, seconds."""
    step_count: int = 0
    """Substeps taken."""

    def copy(self) -> ClothState:
        """An independent copy."""
        return ClothState(self.positions.copy(), self.velocities.copy(), self.time_s,
                          self.step_count)

    def max_speed(self) -> float:
        """Largest particle speed, m/s (rest detection for settling)."""
        return float(np.sqrt((self.velocities**2).sum(axis=1).max()))


@dataclass
class Grasp:
    """Particles held rigidly by a picker: they follow ``target + offsets``."""

    indices: np.ndarray
    """(K,) int32 grasped particles."""
    offsets: np.ndarray
    """(K, 3) particle positions relative to the picker at attach time, metres."""
    target: np.ndarray
    """(3,) current picker position, metres."""


@dataclass
class ClothControl:
    """Inputs of a step: the active grasps (picker name -> Grasp)."""

    grasps: dict[str, Grasp] = field(default_factory=dict)
    """Active grasps (change them through attach/drive/release)."""
    _flat: tuple[list[str], np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = field(
        default=None, repr=False)

    def attach(self, name: str, state: ClothState, point: np.ndarray, radius_m: float) -> Grasp:
        """Grasp the particles within ``radius_m`` of ``point`` (may be empty: a missed grasp).

        Args:
            name: Picker name (e.g. ``left``); replaces that picker's previous grasp.
            state: Current state (positions are read).
            point: (3,) picker position, metres.
            radius_m: Attach radius, metres.

        """
        p = np.asarray(point, dtype=np.float64).reshape(3)
        d = np.linalg.norm(state.positions - p, axis=1)
        return self.hold(name, state, np.flatnonzero(d <= radius_m), p)

    def hold(self, name: str, state: ClothState, indices: np.ndarray, point: np.ndarray) -> Grasp:
        """Grasp the particles ``indices`` with picker ``name`` at ``point`` (3,) metres.

        Particles another picker already holds are left to it; the rest keep their offsets
        from the picker. Replaces that picker's previous grasp.
        """
        p = np.asarray(point, dtype=np.float64).reshape(3)
        taken = {int(i) for g in self.grasps.values() if g is not self.grasps.get(name)
                 for i in g.indices}
        idx = np.array([int(i) for i in indices if int(i) not in taken], dtype=np.int32)
        grasp = Grasp(idx, state.positions[idx] - p, p.copy())
        self.grasps[name] = grasp
        self._flat = None
        return grasp

    def drive(self, name: str, point: np.ndarray) -> None:
        """Move picker ``name`` to ``point`` (3,) metres; applied on the next step."""
        self.grasps[name].target = np.asarray(point, dtype=np.float64).reshape(3).copy()
        self._flat = None

    def release(self, name: str) -> None:
        """Let go of picker ``name``'s particles (no error if it holds nothing)."""
        self.grasps.pop(name, None)
        self._flat = None

    def arrays(self) -> tuple[list[str], np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The grasps as kernel arrays.

        Returns:
            Picker names, their targets (P, 3) float64, and per grasped particle its index
            (K,) int64, offset (K, 3) float64 and picker (K,) int64.

        """
        if self._flat is None:
            names = list(self.grasps)
            grasps = [self.grasps[n] for n in names]
            targets = np.array([g.target for g in grasps], np.float64).reshape(-1, 3)
            if grasps:
                idx = np.concatenate([g.indices for g in grasps]).astype(np.int64)
                off = np.concatenate([g.offsets for g in grasps]).astype(np.float64)
                picker = np.repeat(np.arange(len(grasps)), [len(g.indices) for g in grasps])
            else:
                idx, off, picker = np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros(0, np.int64)
            self._flat = (names, targets, idx, off, picker.astype(np.int64))
        return self._flat


def _edges(triangles: np.ndarray, rest: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unique edges and whether each is a shear edge (the longest edge of some triangle)."""
    t = triangles.astype(np.int64)
    e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    length = np.linalg.norm(rest[e[:, 0]] - rest[e[:, 1]], axis=1).reshape(3, -1)
    longest = (length == length.max(axis=0)).reshape(-1)
    e = np.sort(e, axis=1)
    uniq, inv = np.unique(e, axis=0, return_inverse=True)
    shear = np.zeros(len(uniq), bool)
    np.logical_or.at(shear, inv.reshape(-1), longest)
    return uniq, shear


def _bending_pairs(triangles: np.ndarray, layer: np.ndarray | None) -> np.ndarray:
    """Opposite vertices of triangle pairs sharing an edge (not across a seam fold)."""
    t = triangles.astype(np.int64)
    rows = []
    for a, b, c in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        rows.append(np.column_stack([np.minimum(t[:, a], t[:, b]), np.maximum(t[:, a], t[:, b]),
                                     t[:, c]]))
    e = np.concatenate(rows)
    order = np.lexsort((e[:, 1], e[:, 0]))
    e = e[order]
    same = (e[1:, 0] == e[:-1, 0]) & (e[1:, 1] == e[:-1, 1])
    pairs = np.column_stack([e[:-1, 2][same], e[1:, 2][same]])
    if layer is not None:  # the back and front layer meet at a seam; no bending across it
        la, lb = layer[pairs[:, 0]], layer[pairs[:, 1]]
        pairs = pairs[~(((la == 0) & (lb == 1)) | ((la == 1) & (lb == 0)))]
    return np.sort(pairs, axis=1)


def build_model(
    rest_positions: np.ndarray,
    triangles: np.ndarray,
    *,
    mass_kg: float = 0.5,
    stiffness: float = 0.9,
    layer: np.ndarray | None = None,
    config: SolverConfig | None = None,
    label: str = "",
) -> ClothModel:
    """Build the static model of a triangle cloth (e.g. a garmentfw GarmentMesh).

    Args:
        rest_positions: (N, 3) rest positions, metres (the flat pose: rest lengths come from it).
        triangles: (M, 3) particle indices.
        mass_kg: Total mass in [0.2, 2.0] kg, lumped on particles by triangle area.
        stiffness: Dimensionless bending stiffness in [0, 1].
        layer: (N,) layer ids (0 back, 1 front, 2 seam) of a two-layer garment, or None.
        config: Solver settings (defaults if None).
        label: Name used in error messages (task id).

    Raises:
        SimulationError: Mass or stiffness out of range, or a degenerate mesh.

    """
    cfg = config or SolverConfig()
    if not MASS_RANGE_KG[0] <= mass_kg <= MASS_RANGE_KG[1]:
        raise SimulationError(f"mass {mass_kg} kg outside {MASS_RANGE_KG} kg; pick one inside")
    if not 0.0 <= stiffness <= 1.0:
        raise SimulationError(f"stiffness {stiffness} outside [0, 1]")
    rest = np.asarray(rest_positions, dtype=np.float64)
    tri = np.asarray(triangles, dtype=np.int64)
    if rest.ndim != 2 or rest.shape[1] != 3 or tri.ndim != 2 or tri.shape[1] != 3 or tri.size == 0:
        raise SimulationError(f"bad cloth mesh: positions {rest.shape}, triangles {tri.shape}")
    if tri.min() < 0 or tri.max() >= len(rest):
        raise SimulationError("bad cloth mesh: triangle index out of range")
    area = 0.5 * np.linalg.norm(np.cross(rest[tri[:, 1]] - rest[tri[:, 0]],
                                         rest[tri[:, 2]] - rest[tri[:, 0]]), axis=1)
    if (area <= 1e-10).any():
        raise SimulationError(f"bad cloth mesh: {(area <= 1e-10).sum()} degenerate triangles")
    particle_area = np.zeros(len(rest))
    np.add.at(particle_area, tri.reshape(-1), np.repeat(area / 3.0, 3))
    if (particle_area <= 0).any():
        raise SimulationError("bad cloth mesh: particles that belong to no triangle")
    mass = mass_kg * particle_area / particle_area.sum()
    edges, shear = _edges(tri, rest)
    bend = _bending_pairs(tri, layer)
    s = float(stiffness)
    bend_c = cfg.bend_compliance_soft ** (1 - s) * cfg.bend_compliance_stiff ** s
    pairs = np.concatenate([edges[~shear], edges[shear], bend])
    kind = np.concatenate([np.zeros((~shear).sum()), np.ones(shear.sum()),
                           np.full(len(bend), 2)]).astype(np.int8)
    compliance = np.array([cfg.stretch_compliance, cfg.shear_compliance, bend_c])[kind]
    # sweep order: bending, shear, then stretch (the stiffest last, so that a substep ends with
    # the edges at length), and colour by colour within a kind, so that neighbouring
    # constraints in the sweep are independent
    color = np.zeros(len(pairs), np.int64)
    for k in (0, 1, 2):
        sel = np.flatnonzero(kind == k)
        color[sel] = color_constraints(pairs[sel].astype(np.int64), len(rest))
    order = np.lexsort((pairs[:, 0], color, -kind))
    pairs, kind, compliance = pairs[order], kind[order], compliance[order]
    rest_len = np.linalg.norm(rest[pairs[:, 0]] - rest[pairs[:, 1]], axis=1)
    # self-collision exclusions: pairs joined by a constraint whose rest length is within the
    # contact distance (at coarse resolutions there are none: edges keep particles apart)
    near = pairs[rest_len < 1.2 * cfg.thickness_m]
    both = np.concatenate([near, near[:, ::-1]])
    both = both[np.lexsort((both[:, 1], both[:, 0]))]
    ptr = np.zeros(len(rest) + 1, np.int64)
    np.add.at(ptr, both[:, 0] + 1, 1)
    return ClothModel(
        rest_positions=rest, inv_mass=1.0 / mass, pairs=pairs.astype(np.int32),
        rest_length=rest_len,
        yield_length=np.where(kind == 2, cfg.bend_yield_ratio, 0.0) * rest_len,
        compliance=compliance, kind=kind,
        crease_compliance=np.where(kind == 2, cfg.bend_crease_compliance, compliance),
        exclusion_ptr=np.cumsum(ptr), exclusion_idx=both[:, 1].astype(np.int64),
        triangles=tri.astype(np.int32),
        drag_share=np.full(len(tri), 0.5 if layer is not None and (layer == 1).any() else 1.0),
        mass_kg=float(mass_kg), stiffness=s, config=cfg,
        label=label,
    )
