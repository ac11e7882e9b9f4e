"""``garmentfw bench cloth [--json] [--fidelity]``: speed and fidelity against Newton (CPU).

Speed: the default long sleeve (about 2,200 particles) dropped tilted from 0.3 m onto the table,
self-collision on, one core; our XPBD and Newton's XPBD (particle-particle contact on, the same
contact distance, mesh, timestep and iteration count) run from the same state in the same
process, alternated. Newton's kernel compile time is excluded (one warm-up substep).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import time
from typing import Any

import numpy as np

from garmentfw_sapien_cloth.bench.fidelity import lifted_start

__all__ = ["main", "speed"]


def speed(*, substeps: int = 600, peer_substeps: int = 600, rounds: int = 3,
          peer: bool = True) -> dict:
    """Measure substeps per second of our solver and of Newton's XPBD on the same scenario.

    The headline ``substeps_per_s`` times our whole ``substeps``-long drop (1 s simulated: free
    fall, landing, wrinkling; best of ``rounds``). The ratio compares both solvers on the same
    first ``peer_substeps`` substeps (the whole drop by default), measured in alternation
    ``rounds`` times (best of each; ours runs three times per round because a run of ours
    lasts 0.1 s against the peer's 3 s, so one burst of load from other processes can spoil
    all of ours but not the peer's), so that load from other processes hits both alike.
    """
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from garmentfw.garments import build_mesh, default_spec
    from garmentfw_sapien_cloth.solver import ClothSolver, SolverConfig, model_from_mesh

    mesh = build_mesh(default_spec("long_sleeve"))
    # in vacuum, as the peer (Newton's XPBD has no air drag): the same work on both sides
    cfg = SolverConfig(thickness_m=mesh.layer_gap_m, air_density_kg_m3=0.0)
    model = model_from_mesh(mesh, mass_kg=0.5, stiffness=0.9, config=cfg)
    start = lifted_start(mesh.rest_positions.astype(np.float64))
    warm = ClothSolver(model)
    state = warm.state(start)
    warm.step(state, state, None)  # compile / load the cached kernels

    def ours_run(count: int) -> tuple[float, int]:
        solver = ClothSolver(model)
        st = solver.state(start)
        t0 = time.perf_counter()
        solver.simulate(st, None, count * cfg.dt_s)  # one fused call of ``count`` substeps
        return time.perf_counter() - t0, solver.candidate_count

    best_full, pairs = min(ours_run(substeps) for _ in range(rounds))
    ours = substeps / best_full
    out: dict[str, Any] = {
        "particles": mesh.particle_count,
        "triangles": len(mesh.triangles),
        "constraints": len(model.pairs),
        "dt_s": cfg.dt_s,
        "iterations": cfg.iterations,
        "self_collision": True,
        "substeps_per_s": ours,
        "wall_s_per_sim_s": 1.0 / (ours * cfg.dt_s),
        "candidate_pairs": pairs,
    }
    if peer:
        from garmentfw_sapien_cloth.bench.peer import NewtonCloth

        t0 = time.perf_counter()
        make = lambda: NewtonCloth(  # noqa: E731
            mesh.rest_positions.astype(np.float64), mesh.triangles, start, mass_kg=0.5,
            dt_s=cfg.dt_s, solver="xpbd", iterations=cfg.iterations,
            radius_m=0.5 * cfg.thickness_m, self_contact=True)
        make().step()
        compile_s = time.perf_counter() - t0
        ours_seg: list[float] = []
        theirs_seg: list[float] = []
        for _ in range(rounds):  # ours is short (0.1 s): three tries per peer run (3 s)
            ours_seg.extend(ours_run(peer_substeps)[0] for _ in range(3))
            sim = make()
            t0 = time.perf_counter()
            for _ in range(peer_substeps):
                sim.step()
            theirs_seg.append(time.perf_counter() - t0)
        theirs = peer_substeps / min(theirs_seg)
        ours_seg_rate = peer_substeps / min(ours_seg)
        if peer_substeps == substeps:  # the same runs: report the best of all of them
            out["substeps_per_s"] = max(ours, ours_seg_rate)
            out["wall_s_per_sim_s"] = 1.0 / (out["substeps_per_s"] * cfg.dt_s)
        out.update({
            "peer": "newton 1.8 SolverXPBD (warp CPU, one thread), particle-particle "
                    "self-contact on (radius = thickness / 2), ground contact",
            "peer_substeps_per_s": theirs,
            "peer_setup_and_compile_s": compile_s,
            "ours_same_segment_substeps_per_s": ours_seg_rate,
            "ratio": ours_seg_rate / theirs,
        })
    return out


def main(argv: list[str]) -> int:
    """Entry point of ``garmentfw bench cloth``."""
    parser = argparse.ArgumentParser(prog="garmentfw bench cloth", description=__doc__)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--fidelity", action="store_true",
                        help="run the reference scenarios against Newton's VBD instead")
    parser.add_argument("--substeps", type=int, default=600, help="our substeps to time")
    parser.add_argument("--peer-substeps", type=int, default=600, help="peer substeps to time")
    parser.add_argument("--no-peer", action="store_true",
                        help="skip the Newton peer (runs without the plugin's bench extra)")
    args = parser.parse_args(argv)
    if args.fidelity or not args.no_peer:  # before any work: fail in one line, not after minutes
        from garmentfw_sapien_cloth.bench.peer import require_newton

        if args.fidelity:
            require_newton(purpose="--fidelity (against Newton's VBD)", alternative="")
        else:
            require_newton()
    if args.json:  # Warp prints its start-up banner on stdout: keep stdout for the JSON
        with contextlib.redirect_stdout(sys.stderr):
            result = _compute(args)
        print(json.dumps(result, indent=1))
        return 0
    _print(_compute(args), fidelity=args.fidelity)
    return 0


def _compute(args: argparse.Namespace) -> dict:
    if args.fidelity:
        from garmentfw_sapien_cloth.bench.fidelity import run_all

        return {"scenarios": run_all()}
    return speed(substeps=args.substeps, peer_substeps=args.peer_substeps, peer=not args.no_peer)


def _print(result: dict, *, fidelity: bool) -> None:
    if fidelity:
        rows = result["scenarios"]
        keys = list(rows[0])
        print(" | ".join(keys))
        for r in rows:
            print(" | ".join(f"{r[k]:.3f}" if isinstance(r[k], float) else str(r[k])
                             for k in keys))
        return
    print(f"particles {result['particles']}, dt {result['dt_s']:.5f} s, "
          f"iterations {result['iterations']}, self-collision on")
    print(f"ours : {result['substeps_per_s']:10.1f} substeps/s "
          f"({result['wall_s_per_sim_s']:.3f} wall s per simulated s)")
    if "ratio" in result:
        print(f"peer : {result['peer_substeps_per_s']:10.1f} substeps/s ({result['peer']})")
        print(f"ratio: {result['ratio']:.1f}x (same substeps, alternated)")
