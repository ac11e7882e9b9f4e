"""CPU kernels of the XPBD cloth solver (numba, serial Gauss-Seidel, float64).

The kernels take arrays and numbers only, :func:`advance` grouped into the named tuples of
:mod:`.records`, so a GPU backend can implement the same functions (with a graph-coloured or
Jacobi constraint loop) behind :class:`~.backend.Backend`.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

# fast-math without "nnan"/"ninf": the divergence check must see NaN and inf
_FAST = {"nsz", "arcp", "contract", "afn", "reassoc"}

__all__ = ["advance", "build_candidates", "color_constraints"]



@nb.njit(cache=True, fastmath=_FAST)
def advance(state, model, control, scratch, params):  # pragma: no cover - compiled
    """Advance ``state`` (:mod:`.records`) in place by ``len(control.picker_path)`` substeps.

    Per substep ``s``: integrate (``decay`` is the velocity factor ``exp(-damping dt)``, air
    drag on the ``triangles`` with ``drag`` = 0.5 rho C_d in kg/m^3), put each grasped
    particle ``g`` at ``picker_path[s, grasp_picker[g]] + grasp_offset[g]`` (kinematic), then
    per iteration one Gauss-Seidel sweep over the distance constraints (bending, shear,
    stretch), a refresh of the self-collision candidates when stale and the contact pass;
    table contact, velocities from the position change.

    ``picker_force`` (P, 3) accumulates, summed over the substeps, the force in newtons that
    the cloth exerts on each picker through its held particles (``holder[i]`` is the picker
    holding particle ``i``, or -1): the reaction to the constraint and contact corrections
    the held particles impose on their free neighbours.

    Returns (substeps done, the largest particle speed of the last one in m/s (inf for NaN),
    the candidate array and its scratch twin, new ones when they grew); fewer substeps than
    asked means the last one exceeded ``max_speed``.
    """
    x, v = state.positions, state.velocities
    w_base, pairs, rest, floor = model.inv_mass, model.pairs, model.rest_length, model.yield_length
    compliance, crease = model.compliance, model.crease_compliance
    excl_ptr, excl_idx, triangles, drag_share = (model.exclusion_ptr, model.exclusion_idx,
                                                 model.triangles, model.drag_share)
    grasp_idx, grasp_offset, grasp_picker = control.grasp_idx, control.grasp_offset, control.grasp_picker
    picker_path, holder, picker_force = control.picker_path, control.holder, control.picker_force
    x_prev, w, lam, cand, raw = scratch.x_prev, scratch.w, scratch.lam, scratch.cand, scratch.raw
    work, xs, cand_state, anchor = scratch.work, scratch.xs, scratch.cand_state, scratch.anchor
    dt, gravity, decay, iterations = params.dt, params.gravity, params.decay, params.iterations
    table_z, table_mu, self_d, self_mu = params.table_z, params.table_mu, params.self_d, params.self_mu
    self_collision, max_speed, radius, margin = (params.self_collision, params.max_speed,
                                                 params.radius, params.margin)
    drag = params.drag
    n = x.shape[0]
    inv_dt2 = 1.0 / (dt * dt)
    inv_dt = 1.0 / dt
    vmax = 0.0
    sensing = grasp_idx.shape[0] > 0
    for s in range(picker_path.shape[0]):
        if drag > 0.0:
            _air_drag(x, v, w_base, triangles, drag_share, drag, dt)
        for i in range(n):
            w[i] = w_base[i]
            x_prev[i, 0] = x[i, 0]
            x_prev[i, 1] = x[i, 1]
            x_prev[i, 2] = x[i, 2]
            v[i, 0] *= decay
            v[i, 1] *= decay
            v[i, 2] = v[i, 2] * decay + gravity * dt
            x[i, 0] += v[i, 0] * dt
            x[i, 1] += v[i, 1] * dt
            x[i, 2] += v[i, 2] * dt
        _hold(x, w, grasp_idx, grasp_offset, grasp_picker, picker_path, s)
        if iterations > 1:
            for c in range(lam.shape[0]):
                lam[c] = 0.0
        for _it in range(iterations):
            _distances(x, w, pairs, rest, floor, compliance, crease, lam, inv_dt2, iterations,
                       holder, picker_force, sensing)
            if self_collision:  # the list, checked at the positions the contacts see
                cand, raw = _refresh(x, anchor, radius, margin, excl_ptr, excl_idx, cand, raw,
                                     work, xs, cand_state)
                _self_contacts(x, x_prev, w, cand, cand_state[1], self_d, self_mu, holder,
                               picker_force, inv_dt2, sensing)
        _table(x, x_prev, w, table_z, table_mu)
        vmax2 = 0.0
        for i in range(n):
            s2 = 0.0
            for k in range(3):
                vk = (x[i, k] - x_prev[i, k]) * inv_dt
                v[i, k] = vk
                s2 += vk * vk
            if not s2 <= vmax2:  # also catches NaN
                vmax2 = s2 if s2 == s2 else math.inf
        vmax = math.sqrt(vmax2)
        if not vmax <= max_speed:
            return s + 1, vmax, cand, raw
    return picker_path.shape[0], vmax, cand, raw


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _hold(x, w, grasp_idx, grasp_offset, grasp_picker, picker_path, s):  # pragma: no cover
    """Put the grasped particles on their pickers (substep ``s`` of the path), kinematic."""
    for g in range(grasp_idx.shape[0]):
        i = grasp_idx[g]
        w[i] = 0.0
        for k in range(3):
            x[i, k] = picker_path[s, grasp_picker[g], k] + grasp_offset[g, k]


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _air_drag(x, v, w, triangles, drag_share, drag, dt):  # pragma: no cover - compiled
    """Pressure drag of still air on each triangle (``drag`` = 0.5 rho C_d, kg/m^3).

    A triangle of area A moving with its vertices' mean velocity u feels the force
    ``-drag_share drag A (u.n)|u.n| n`` along its normal n, shared equally by its vertices
    (``drag_share``: its layer's share of the garment's drag); the velocity change of a
    substep is capped so that it never reverses u.n.
    """
    third = 1.0 / 3.0
    for t in range(triangles.shape[0]):
        a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        e1x, e1y, e1z = x[b, 0] - x[a, 0], x[b, 1] - x[a, 1], x[b, 2] - x[a, 2]
        e2x, e2y, e2z = x[c, 0] - x[a, 0], x[c, 1] - x[a, 1], x[c, 2] - x[a, 2]
        nx = e1y * e2z - e1z * e2y  # |n| = 2 A
        ny = e1z * e2x - e1x * e2z
        nz = e1x * e2y - e1y * e2x
        n2 = nx * nx + ny * ny + nz * nz
        un = ((v[a, 0] + v[b, 0] + v[c, 0]) * nx + (v[a, 1] + v[b, 1] + v[c, 1]) * ny
              + (v[a, 2] + v[b, 2] + v[c, 2]) * nz) * third  # u.n = |n| x normal speed
        if n2 < 1e-16 or un == 0.0:
            continue
        # per vertex dv = -(k w |u.n|) (u.n) n / |n|^2, k = drag share dt / 6: that is
        # F / 3 = -drag A un |un| n_hat / 3 with A = |n| / 2, un = u.n / |n|; the factor
        # k w |u.n| (the share of the normal speed removed) is capped at 1
        k = drag * drag_share[t] * dt * (0.5 * third) * abs(un)
        base = un / n2
        for m in range(3):
            i = a if m == 0 else (b if m == 1 else c)
            f = -min(k * w[i], 1.0) * base
            v[i, 0] += f * nx
            v[i, 1] += f * ny
            v[i, 2] += f * nz


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _distances(x, w, pairs, rest, floor, compliance, crease, lam, inv_dt2, iterations,
               holder, picker_force, sensing):  # pragma: no cover
    """One sweep over the distance constraints (bending, shear, stretch, in that order).

    A constraint shorter than its ``floor`` (m), a bending pair folded past its yield, takes
    its ``crease`` compliance (m/N) instead of ``compliance`` (inf: inactive). While
    ``sensing``, the reaction of every correction that a held particle (``holder`` >= 0)
    imposes on a free one is added to its picker's force (N).
    """
    for c in range(pairs.shape[0]):
        i, j = pairs[c, 0], pairs[c, 1]
        wi, wj = w[i], w[j]
        dx = x[i, 0] - x[j, 0]
        dy = x[i, 1] - x[j, 1]
        dz = x[i, 2] - x[j, 2]
        d = math.sqrt(dx * dx + dy * dy + dz * dz)
        comp = compliance[c]
        if d < floor[c]:
            comp = crease[c]
            if comp == math.inf:
                continue
        alpha = comp * inv_dt2
        den = d * (wi + wj + alpha)
        if den < 1e-20:
            continue
        if iterations == 1:  # lambda starts at 0: the XPBD update needs no history
            s = (rest[c] - d) / den
        else:
            dlam = (rest[c] - d - alpha * lam[c]) * d / den
            lam[c] += dlam
            s = dlam / d
        _push(x, i, j, wi * s, wj * s, dx, dy, dz)
        if sensing and (wi == 0.0 or wj == 0.0):
            _sense(holder, picker_force, i, j, wi, wj, s * inv_dt2, dx, dy, dz)


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _sense(holder, picker_force, i, j, wi, wj, f, px, py, pz):  # pragma: no cover - compiled
    """Add the reaction of a correction between held and free particles to the picker force.

    The free particle moved by ``-w_j s p`` (or ``+w_i s p``), a force ``m dx / dt^2`` =
    ``-/+ s p / dt^2`` on it; the holder's picker feels the opposite (``f`` = s / dt^2).
    """
    if wi == 0.0 and wj != 0.0 and holder[i] >= 0:
        k = holder[i]
        picker_force[k, 0] += f * px
        picker_force[k, 1] += f * py
        picker_force[k, 2] += f * pz
    elif wj == 0.0 and wi != 0.0 and holder[j] >= 0:
        k = holder[j]
        picker_force[k, 0] -= f * px
        picker_force[k, 1] -= f * py
        picker_force[k, 2] -= f * pz


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _push(x, i, j, ai, aj, px, py, pz):  # pragma: no cover - compiled
    """Move particle ``i`` by ``ai p`` and ``j`` by ``-aj p`` (p = (px, py, pz), metres)."""
    x[i, 0] += ai * px
    x[i, 1] += ai * py
    x[i, 2] += ai * pz
    x[j, 0] -= aj * px
    x[j, 1] -= aj * py
    x[j, 2] -= aj * pz


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _self_contacts(x, x_prev, w, cand, n_cand, self_d, self_mu, holder, picker_force, inv_dt2,
                   sensing):  # pragma: no cover
    """Push apart candidate pairs closer than ``self_d`` (m), with Coulomb-like friction.

    While ``sensing``, a push between a held and a free particle adds its reaction to the
    holder's picker force (N), as in :func:`_distances`.
    """
    d2max = self_d * self_d
    for c in range(n_cand):
        i, j = cand[c, 0], cand[c, 1]
        dx = x[i, 0] - x[j, 0]
        dy = x[i, 1] - x[j, 1]
        dz = x[i, 2] - x[j, 2]
        d2 = dx * dx + dy * dy + dz * dz
        if d2 >= d2max or d2 < 1e-18:
            continue
        wsum = w[i] + w[j]
        if wsum == 0.0:
            continue
        d = math.sqrt(d2)
        nx, ny, nz = dx / d, dy / d, dz / d
        pen = self_d - d
        # relative motion this substep, tangential part damped by friction
        rx = (x[i, 0] - x_prev[i, 0]) - (x[j, 0] - x_prev[j, 0])
        ry = (x[i, 1] - x_prev[i, 1]) - (x[j, 1] - x_prev[j, 1])
        rz = (x[i, 2] - x_prev[i, 2]) - (x[j, 2] - x_prev[j, 2])
        rn = rx * nx + ry * ny + rz * nz
        tx, ty, tz = rx - rn * nx, ry - rn * ny, rz - rn * nz
        tl = math.sqrt(tx * tx + ty * ty + tz * tz)
        f = 0.0
        if tl > 1e-12:
            f = min(self_mu * pen / tl, 1.0)
        ai, aj = w[i] / wsum, w[j] / wsum
        px, py, pz = pen * nx - f * tx, pen * ny - f * ty, pen * nz - f * tz
        _push(x, i, j, ai, aj, px, py, pz)
        if sensing and (w[i] == 0.0 or w[j] == 0.0):
            # the free particle moved by -aj p (or +ai p); m = 1 / w, so s = 1 / wsum
            _sense(holder, picker_force, i, j, w[i], w[j], inv_dt2 / wsum, px, py, pz)


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _table(x, x_prev, w, table_z, mu):  # pragma: no cover
    """Keep particles above ``table_z`` (m) with static/kinetic friction on the contact."""
    for i in range(x.shape[0]):
        pen = table_z - x[i, 2]
        if pen <= 0.0 or w[i] == 0.0:
            continue
        x[i, 2] = table_z
        tx = x[i, 0] - x_prev[i, 0]
        ty = x[i, 1] - x_prev[i, 1]
        tl = math.sqrt(tx * tx + ty * ty)
        if tl < mu * pen:
            x[i, 0] = x_prev[i, 0]
            x[i, 1] = x_prev[i, 1]
        elif tl > 0.0:
            f = mu * pen / tl
            x[i, 0] -= f * tx
            x[i, 1] -= f * ty


@nb.njit(cache=True)
def color_constraints(pairs, n):  # pragma: no cover - compiled
    """Greedy colouring: constraints (rows of particle indices) of one colour share no particle.

    Colours are the parallel batches of a GPU backend; on the CPU, independent neighbours in
    the sweep let the core overlap them.

    Returns the colour of each constraint (at most 64 colours; overflow goes to colour 63).
    """
    used = np.zeros(n, dtype=np.uint64)
    color = np.empty(pairs.shape[0], dtype=np.int64)
    for c in range(pairs.shape[0]):
        taken = np.uint64(0)
        for m in range(pairs.shape[1]):
            taken |= used[pairs[c, m]]
        k = 0
        while k < 63 and (taken >> np.uint64(k)) & np.uint64(1):
            k += 1
        color[c] = k
        bit = np.uint64(1) << np.uint64(k)
        for m in range(pairs.shape[1]):
            used[pairs[c, m]] |= bit
    return color


@nb.njit(cache=True)
def build_candidates(x, radius, excl_ptr, excl_idx, out):  # pragma: no cover - compiled
    """Particle pairs closer than ``radius`` (m) that share no constraint (see :func:`_build`).

    Writes them into ``out`` (K, 2), sorted by (i, j); returns their count, or ``-count`` when
    ``out`` was too small.
    """
    n = x.shape[0]
    return _build(x, radius, excl_ptr, excl_idx, out, np.empty_like(out),
                  np.empty(scratch_size(n), dtype=np.int64), np.empty((n, 3)))


@nb.njit(cache=True)
def scratch_size(n):  # pragma: no cover - compiled
    """Length of the int64 scratch array of :func:`_build` for ``n`` particles."""
    return 3 * n + 1 + 2 * (_max_cells(n) + 1)


@nb.njit(cache=True, inline="always")
def _max_cells(n):  # pragma: no cover - compiled
    return 8 * n + 4096


@nb.njit(cache=True, fastmath=_FAST)
def _build(x, radius, excl_ptr, excl_idx, out, raw, work, xs):  # pragma: no cover - compiled
    """Particle pairs closer than ``radius`` (m) that share no constraint, via a uniform grid.

    Counting sort of the particles into cells of size ``radius`` over their bounding box (a
    dense grid, coarsened when the box is huge), with a cell-ordered copy of the positions;
    each cell is tested against itself and the 13 neighbour cells after it (half stencil), so
    every pair is tested once. Writes pairs (i < j) into ``out`` (K, 2) sorted by (i, j), so
    that the contact pass visits the pairs in contact in the same order whatever else the list
    holds. Returns their count, or ``-count`` when ``out`` was too small (grow it and call
    again).

    ``raw`` (like ``out``), ``work`` (int64, :func:`scratch_size`) and ``xs`` (N, 3) are
    scratch buffers, kept by the caller so that a rebuild allocates nothing.
    """
    n = x.shape[0]
    lo0 = hi0 = x[0, 0]
    lo1 = hi1 = x[0, 1]
    lo2 = hi2 = x[0, 2]
    for i in range(n):
        lo0, hi0 = min(lo0, x[i, 0]), max(hi0, x[i, 0])
        lo1, hi1 = min(lo1, x[i, 1]), max(hi1, x[i, 1])
        lo2, hi2 = min(lo2, x[i, 2]), max(hi2, x[i, 2])
    cell = radius
    while True:
        d0 = int((hi0 - lo0) / cell) + 1
        d1 = int((hi1 - lo1) / cell) + 1
        d2 = int((hi2 - lo2) / cell) + 1
        if d0 * d1 * d2 <= _max_cells(n):
            break
        cell *= 1.5
    inv = 1.0 / cell
    ncell = d0 * d1 * d2
    key = work[:n]
    order = work[n:2 * n]
    count = work[2 * n:3 * n + 1]  # the radix sort's counts
    start = work[3 * n + 1:3 * n + 2 + ncell]
    fill = work[3 * n + 2 + ncell:3 * n + 2 + 2 * ncell]
    start[:] = 0
    for i in range(n):
        ca = min(int((x[i, 0] - lo0) * inv), d0 - 1)
        cb = min(int((x[i, 1] - lo1) * inv), d1 - 1)
        cc = min(int((x[i, 2] - lo2) * inv), d2 - 1)
        key[i] = (ca * d1 + cb) * d2 + cc
        start[key[i] + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    fill[:] = start[:ncell]
    for i in range(n):  # positions in cell order
        s = fill[key[i]]
        order[s] = i
        for k in range(3):
            xs[s, k] = x[i, k]
        fill[key[i]] += 1
    m = _find_pairs(xs, key, order, start, d0, d1, d2, radius * radius, raw, False)
    if m < 0:  # some cell had no room for all its tests: again, checking every write
        m = _find_pairs(xs, key, order, start, d0, d1, d2, radius * radius, raw, True)
    cap = out.shape[0]
    if m > cap:
        return -m
    _sort_pairs(raw, out, m, order, count)
    kept = 0  # drop the pairs that share a short constraint
    for k in range(m):
        i, j = raw[k, 0], raw[k, 1]
        excluded = False
        for e in range(excl_ptr[i], excl_ptr[i + 1]):
            if excl_idx[e] == j:
                excluded = True
                break
        out[kept, 0] = i
        out[kept, 1] = j
        kept += not excluded
    return kept


@nb.njit(cache=True, fastmath=_FAST)
def _find_pairs(xs, key, order, start, d0, d1, d2, r2, raw, guarded):  # pragma: no cover
    """The grid's pair tests of :func:`_build`: slot pairs (p, q) closer than sqrt(``r2``).

    Writes the cell-order slot pairs into ``raw`` and returns their count. Every tested pair
    is written and kept on a hit (no branch). Unless ``guarded``, a cell whose tests might not
    fit in ``raw`` stops the search (returns -1); ``guarded`` checks every write instead and
    counts the hits that did not fit.
    """
    n = order.shape[0]
    cap = raw.shape[0]
    m = 0
    c = 0
    while c < n:  # the occupied cells, in cell order
        cell_id = key[order[c]]
        p0 = c
        p1 = start[cell_id + 1]
        c = p1
        ca = cell_id // (d1 * d2)
        cb = (cell_id // d2) % d1
        cc = cell_id % d2
        for da in range(2):
            if ca + da >= d0:
                continue
            for db in range(-1, 2):
                if (da == 0 and db < 0) or not 0 <= cb + db < d1:
                    continue
                own_row = da == 0 and db == 0
                base = ((ca + da) * d1 + cb + db) * d2
                q0 = start[base + (cc if own_row else max(cc - 1, 0))]
                q1 = start[base + min(cc + 2, d2)]
                if not guarded and m + (p1 - p0) * (q1 - q0) > cap:
                    return -1
                for p in range(p0, p1):
                    xp, yp, zp = xs[p, 0], xs[p, 1], xs[p, 2]
                    for q in range(max(q0, p + 1) if own_row else q0, q1):
                        dx = xp - xs[q, 0]
                        dy = yp - xs[q, 1]
                        dz = zp - xs[q, 2]
                        if not guarded or m < cap:
                            raw[m, 0] = p
                            raw[m, 1] = q
                        m += dx * dx + dy * dy + dz * dz < r2
    return m


@nb.njit(cache=True, fastmath=_FAST)
def _sort_pairs(raw, tmp, m, order, count):  # pragma: no cover - compiled
    """Turn the ``m`` cell-order slot pairs of ``raw`` into particle pairs (i < j) sorted by (i, j).

    A two-pass radix sort: a stable counting sort by j into ``tmp``, then by i back into ``raw``.
    ``order`` maps slots to particles; ``count`` (N + 1, int64) is scratch.
    """
    for k in range(m):
        a, b = order[raw[k, 0]], order[raw[k, 1]]
        raw[k, 0] = min(a, b)
        raw[k, 1] = max(a, b)
    _counting_sort(raw, tmp, m, 1, count)
    _counting_sort(tmp, raw, m, 0, count)


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _counting_sort(src, dst, m, column, count):  # pragma: no cover - compiled
    """Copy the first ``m`` rows of ``src`` into ``dst``, stably sorted by ``src[:, column]``."""
    count[:] = 0
    for k in range(m):
        count[src[k, column] + 1] += 1
    for i in range(count.shape[0] - 1):
        count[i + 1] += count[i]
    for k in range(m):
        key = src[k, column]
        s = count[key]
        dst[s, 0] = src[k, 0]
        dst[s, 1] = src[k, 1]
        count[key] = s + 1


@nb.njit(cache=True, fastmath=_FAST)
def _refresh(x, anchor, radius, margin, excl_ptr, excl_idx, cand, raw, work, xs,
             state):  # pragma: no cover - compiled
    """Rebuild the candidate list when it may have become stale (a Verlet list with a skin).

    Called between the constraint sweep and the contact pass, with the positions ``x`` the
    contacts will see. The list holds the pairs within ``radius`` = contact distance +
    ``margin`` (m) of the positions ``anchor`` it was built at. A pair outside it closes by at
    most the sum of the two particles' displacements since then, relative to any common
    translation (the centre of the displacements' bounding box keeps the largest ones small),
    so the list is complete while the two largest displacements sum to less than ``margin``;
    otherwise, or when it was never built (``state[0] == 0``), it is rebuilt (grown when too
    small).

    ``state`` is int64 [built, count, unused, builds so far]. Returns the candidate array and
    its scratch twin ``raw`` (new ones when they grew).
    """
    n = x.shape[0]
    if state[0] != 0:
        lo0 = lo1 = lo2 = math.inf
        hi0 = hi1 = hi2 = -math.inf
        for i in range(n):
            u0 = x[i, 0] - anchor[i, 0]
            u1 = x[i, 1] - anchor[i, 1]
            u2 = x[i, 2] - anchor[i, 2]
            lo0, hi0 = min(lo0, u0), max(hi0, u0)
            lo1, hi1 = min(lo1, u1), max(hi1, u1)
            lo2, hi2 = min(lo2, u2), max(hi2, u2)
        m0 = 0.5 * (lo0 + hi0)
        m1 = 0.5 * (lo1 + hi1)
        m2 = 0.5 * (lo2 + hi2)
        first = 0.0  # the two largest squared displacements
        second = 0.0
        for i in range(n):
            d0 = x[i, 0] - anchor[i, 0] - m0
            d1 = x[i, 1] - anchor[i, 1] - m1
            d2 = x[i, 2] - anchor[i, 2] - m2
            s2 = d0 * d0 + d1 * d1 + d2 * d2
            if s2 > second:
                if s2 > first:
                    second = first
                    first = s2
                else:
                    second = s2
        if math.sqrt(first) + math.sqrt(second) < margin:
            return cand, raw
    for i in range(n):
        for k in range(3):
            if not math.isfinite(x[i, k]):
                return cand, raw  # the divergence check of the substep reports it
    count = _build(x, radius, excl_ptr, excl_idx, cand, raw, work, xs)
    if count < 0:  # grow the list (kept from now on: the caller takes the returned arrays)
        cand = np.zeros((2 * -count, 2), dtype=np.int64)
        raw = np.empty_like(cand)
        count = _build(x, radius, excl_ptr, excl_idx, cand, raw, work, xs)
    state[0] = 1
    state[1] = count
    state[3] += 1
    for i in range(n):
        for k in range(3):
            anchor[i, k] = x[i, k]
    return cand, raw
