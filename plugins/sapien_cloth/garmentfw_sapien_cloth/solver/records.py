"""The arguments of the solver kernel, grouped as Newton groups them (numba named tuples).

:func:`~.kernels_cpu.advance` takes five records instead of forty positional arrays and numbers:
what does not change for a garment (:class:`KernelModel`), the particles' state
(:class:`KernelState`), the grasps and their paths (:class:`KernelControl`), the solver's own
working arrays (:class:`KernelScratch`) and the scalar settings (:class:`KernelParams`). Fields
are read by name inside the kernel, so two arguments can no longer be swapped silently. Units:
metres, seconds, kilograms.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["KernelControl", "KernelModel", "KernelParams", "KernelScratch", "KernelState"]


class KernelModel(NamedTuple):
    """The garment's static arrays (:class:`~.model.ClothModel`)."""

    inv_mass: np.ndarray
    """(N,) inverse particle masses, 1/kg."""
    pairs: np.ndarray
    """(C, 2) int particle pairs of the distance constraints."""
    rest_length: np.ndarray
    """(C,) rest lengths, metres."""
    yield_length: np.ndarray
    """(C,) length below which a bending pair has yielded into a crease, metres (0: never)."""
    compliance: np.ndarray
    """(C,) XPBD compliance, m/N."""
    crease_compliance: np.ndarray
    """(C,) compliance of a yielded pair, m/N."""
    exclusion_ptr: np.ndarray
    """(N + 1,) CSR offsets of the particles each particle does not collide with."""
    exclusion_idx: np.ndarray
    """The CSR column indices of those exclusions."""
    triangles: np.ndarray
    """(T, 3) int triangles that feel air drag."""
    drag_share: np.ndarray
    """(T,) each triangle's share of its layer's drag, dimensionless."""


class KernelState(NamedTuple):
    """The particles, advanced in place."""

    positions: np.ndarray
    """(N, 3) positions, metres."""
    velocities: np.ndarray
    """(N, 3) velocities, m/s."""


class KernelControl(NamedTuple):
    """The grasps and where their pickers go."""

    grasp_idx: np.ndarray
    """(G,) int grasped particles."""
    grasp_offset: np.ndarray
    """(G, 3) each grasped particle's offset from its picker, metres."""
    grasp_picker: np.ndarray
    """(G,) int picker of each grasped particle."""
    picker_path: np.ndarray
    """(S, P, 3) picker positions of each substep, metres (S substeps)."""
    holder: np.ndarray
    """(N,) int picker holding each particle, -1 for none."""
    picker_force: np.ndarray
    """(P, 3) accumulates the cloth's force on each picker summed over the substeps, N."""


class KernelScratch(NamedTuple):
    """The solver's working arrays (kept between calls)."""

    x_prev: np.ndarray
    """(N, 3) positions at the start of the substep, metres."""
    w: np.ndarray
    """(N,) inverse masses of this substep (grasped particles 0), 1/kg."""
    lam: np.ndarray
    """(C,) XPBD Lagrange multipliers."""
    cand: np.ndarray
    """Self-collision candidate pairs (may be replaced by a larger array: :func:`advance` returns it)."""
    raw: np.ndarray
    """The candidate list's scratch twin (replaced with ``cand``)."""
    work: np.ndarray
    """Cell-sort scratch of the candidate builds."""
    xs: np.ndarray
    """Sorted-position scratch of the candidate builds."""
    cand_state: np.ndarray
    """Candidate-list bookkeeping (count, staleness, builds)."""
    anchor: np.ndarray
    """(N, 3) positions at the last candidate build, metres."""


class KernelParams(NamedTuple):
    """The scalar settings of one call."""

    dt: float
    """Substep, seconds."""
    gravity: float
    """Gravity along z, m/s^2."""
    decay: float
    """Velocity factor per substep, ``exp(-damping dt)``."""
    iterations: int
    """Constraint sweeps per substep."""
    table_z: float
    """Height of the particles' contact with the table, metres."""
    table_mu: float
    """Table friction coefficient."""
    self_d: float
    """Self-contact distance (the cloth thickness), metres."""
    self_mu: float
    """Self-contact friction coefficient."""
    self_collision: bool
    """Resolve self-contacts."""
    max_speed: float
    """Stop when a particle is faster, m/s."""
    radius: float
    """Candidate search radius (thickness plus margin), metres."""
    margin: float
    """Skin of the candidate list, metres."""
    drag: float
    """0.5 rho C_d of the air drag, kg/m^3 (0: none)."""
