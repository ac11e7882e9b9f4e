"""CPU kernels of the XPBD cloth solver (numba, serial Gauss-Seidel, float64).

The kernels take plain arrays only, so a GPU backend can implement the same functions (with a
graph-coloured or Jacobi constraint loop) behind :class:`~.backend.Backend`.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

# fast-math without "nnan"/"ninf": the divergence check must see NaN and inf
_FAST = {"nsz", "arcp", "contract", "afn", "reassoc"}

__all__ = ["build_candidates", "color_constraints", "refresh_candidates", "substep"]



@nb.njit(cache=True, fastmath=_FAST)
def substep(
    x, v, x_prev, w, w_base, pairs, rest, compliance, lam, cand, n_cand,
    grasp_idx, grasp_target, dt, gravity, decay, iterations,
    table_z, table_mu, self_d, self_mu,
):  # pragma: no cover - compiled
    """Advance positions ``x`` and velocities ``v`` by one substep of ``dt`` seconds in place.

    ``decay`` is the velocity factor of the substep, ``exp(-damping * dt)``.

    Returns the largest particle speed after the step (m/s), or ``inf`` when a value is NaN.
    """
    n = x.shape[0]
    for i in range(n):
        w[i] = w_base[i]
        for k in range(3):
            x_prev[i, k] = x[i, k]
        if w[i] > 0.0:
            v[i, 0] *= decay
            v[i, 1] *= decay
            v[i, 2] = v[i, 2] * decay + gravity * dt
            for k in range(3):
                x[i, k] += v[i, k] * dt
    for g in range(grasp_idx.shape[0]):  # grasped particles follow the picker kinematically
        i = grasp_idx[g]
        w[i] = 0.0
        for k in range(3):
            x[i, k] = grasp_target[g, k]
    inv_dt2 = 1.0 / (dt * dt)
    if iterations > 1:
        for c in range(lam.shape[0]):
            lam[c] = 0.0
    for _it in range(iterations):
        for c in range(pairs.shape[0]):
            i, j = pairs[c, 0], pairs[c, 1]
            wi, wj = w[i], w[j]
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            dz = x[i, 2] - x[j, 2]
            d = math.sqrt(dx * dx + dy * dy + dz * dz)
            alpha = compliance[c] * inv_dt2
            den = d * (wi + wj + alpha)
            if den < 1e-20:
                continue
            if iterations == 1:  # lambda starts at 0: the XPBD update needs no history
                s = (rest[c] - d) / den
            else:
                dlam = (rest[c] - d - alpha * lam[c]) * d / den
                lam[c] += dlam
                s = dlam / d
            ci, cj = wi * s, wj * s
            x[i, 0] += ci * dx
            x[i, 1] += ci * dy
            x[i, 2] += ci * dz
            x[j, 0] -= cj * dx
            x[j, 1] -= cj * dy
            x[j, 2] -= cj * dz
        _self_contacts(x, x_prev, w, cand, n_cand, self_d, self_mu)
    _table(x, x_prev, w, table_z, table_mu)
    vmax2 = 0.0
    inv_dt = 1.0 / dt
    for i in range(n):
        s2 = 0.0
        for k in range(3):
            vk = (x[i, k] - x_prev[i, k]) * inv_dt
            v[i, k] = vk
            s2 += vk * vk
        if not s2 <= vmax2:  # also catches NaN
            vmax2 = s2 if s2 == s2 else math.inf
            if vmax2 == math.inf:
                return math.inf
    return math.sqrt(vmax2)


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def _self_contacts(x, x_prev, w, cand, n_cand, self_d, self_mu):  # pragma: no cover
    """Push apart candidate pairs closer than ``self_d`` (m), with Coulomb-like friction."""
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
        x[i, 0] += ai * px
        x[i, 1] += ai * py
        x[i, 2] += ai * pz
        x[j, 0] -= aj * px
        x[j, 1] -= aj * py
        x[j, 2] -= aj * pz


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
    """Greedy colouring: constraints of one colour share no particle.

    Colours are the parallel batches of a GPU backend; on the CPU, independent neighbours in
    the sweep let the core overlap them.

    Returns the colour of each constraint (at most 64 colours; overflow goes to colour 63).
    """
    used = np.zeros(n, dtype=np.uint64)
    color = np.empty(pairs.shape[0], dtype=np.int64)
    for c in range(pairs.shape[0]):
        i, j = pairs[c, 0], pairs[c, 1]
        taken = used[i] | used[j]
        k = 0
        while k < 63 and (taken >> np.uint64(k)) & np.uint64(1):
            k += 1
        color[c] = k
        bit = np.uint64(1) << np.uint64(k)
        used[i] |= bit
        used[j] |= bit
    return color


@nb.njit(cache=True)
def build_candidates(x, radius, excl_ptr, excl_idx, out):  # pragma: no cover - compiled
    """Particle pairs closer than ``radius`` (m) that share no constraint, via a uniform grid.

    Counting sort of the particles into cells of size ``radius`` over their bounding box (a
    dense grid, coarsened when the box is huge). Writes pairs (i < j) into ``out`` (K, 2) and
    returns their count, or ``-count`` when ``out`` was too small (grow it and call again).
    """
    n = x.shape[0]
    lo = np.empty(3)
    hi = np.empty(3)
    for k in range(3):
        lo[k] = x[0, k]
        hi[k] = x[0, k]
    for i in range(n):
        for k in range(3):
            lo[k] = min(lo[k], x[i, k])
            hi[k] = max(hi[k], x[i, k])
    cell = radius
    while True:
        dims = np.empty(3, dtype=np.int64)
        for k in range(3):
            dims[k] = int((hi[k] - lo[k]) / cell) + 1
        if dims[0] * dims[1] * dims[2] <= 4 * n + 4096:
            break
        cell *= 1.5
    inv = 1.0 / cell
    cid = np.empty((n, 3), dtype=np.int64)
    start = np.zeros(dims[0] * dims[1] * dims[2] + 1, dtype=np.int64)
    for i in range(n):
        for k in range(3):
            cid[i, k] = min(int((x[i, k] - lo[k]) * inv), dims[k] - 1)
        start[(cid[i, 0] * dims[1] + cid[i, 1]) * dims[2] + cid[i, 2] + 1] += 1
    for c in range(1, start.shape[0]):
        start[c] += start[c - 1]
    fill = start.copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = (cid[i, 0] * dims[1] + cid[i, 1]) * dims[2] + cid[i, 2]
        order[fill[c]] = i
        fill[c] += 1
    r2 = radius * radius
    count = 0
    cap = out.shape[0]
    for i in range(n):
        for ax in range(max(cid[i, 0] - 1, 0), min(cid[i, 0] + 2, dims[0])):
            for ay in range(max(cid[i, 1] - 1, 0), min(cid[i, 1] + 2, dims[1])):
                base = (ax * dims[1] + ay) * dims[2]
                c0 = base + max(cid[i, 2] - 1, 0)
                c1 = base + min(cid[i, 2] + 2, dims[2])
                for s in range(start[c0], start[c1]):
                    j = order[s]
                    if j <= i:
                        continue
                    dx = x[i, 0] - x[j, 0]
                    dy = x[i, 1] - x[j, 1]
                    dz = x[i, 2] - x[j, 2]
                    if dx * dx + dy * dy + dz * dz >= r2:
                        continue
                    excluded = False
                    for e in range(excl_ptr[i], excl_ptr[i + 1]):
                        if excl_idx[e] == j:
                            excluded = True
                            break
                    if not excluded:
                        if count < cap:
                            out[count, 0] = i
                            out[count, 1] = j
                        count += 1
    return count if count <= cap else -count


@nb.njit(cache=True)
def refresh_candidates(x, anchor, radius, half_margin, excl_ptr, excl_idx, out, state):
    """Rebuild the candidate list when it may have become stale.

    Stale: some particle moved more than ``half_margin`` (m) relative to the common translation
    since the last build, or it was never built (``state[0] == 0``) or overflowed.

    ``state`` is int64 [built, count, overflow]. Returns True when it rebuilt.
    """  # pragma: no cover - compiled
    n = x.shape[0]
    if state[0] != 0 and state[2] == 0:
        mean = np.zeros(3)
        for i in range(n):
            for k in range(3):
                mean[k] += x[i, k] - anchor[i, k]
        for k in range(3):
            mean[k] /= n
        limit = half_margin * half_margin
        moved = False
        for i in range(n):
            d2 = 0.0
            for k in range(3):
                d = x[i, k] - anchor[i, k] - mean[k]
                d2 += d * d
            if d2 >= limit:
                moved = True
                break
        if not moved:
            return False
    for i in range(n):
        for k in range(3):
            if not math.isfinite(x[i, k]):
                return False
    count = build_candidates(x, radius, excl_ptr, excl_idx, out)
    state[0] = 1
    state[2] = 1 if count < 0 else 0
    state[1] = min(abs(count), out.shape[0])
    for i in range(n):
        for k in range(3):
            anchor[i, k] = x[i, k]
    return True
