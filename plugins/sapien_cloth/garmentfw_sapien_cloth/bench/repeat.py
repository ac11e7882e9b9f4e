"""``garmentfw bench repeat``: how much of a fling's reward its state and action decide.

For each of the first ``--tasks`` stored hard test tasks of the category, ``--flings`` random
valid flings of the random policy (seeded from ``(--seed, task)``) are each carried out
``--repeats`` times from the same reset state: once as chosen, then with each grasp point
moved in x and y by a normal draw of ``--jitter-m`` metres standard deviation (less than the
camera's pixel at the default). Every outcome is scored by APS-Net's reward (``delta_r_c``,
``delta_r_i``, ``delta_r_k`` with the mirror-aware keypoint term, the same terms training
regresses) and by FlingBot's ``delta_coverage``.

Per term the report gives the total variance over all outcomes and the pooled variance within
the repeats of one fling. Their ratio ``within / total`` is the lowest held-out MSE, as a share
of the mean predictor's, that any predictor of the term can reach when it knows the state and
the action only to within the jitter: a head's ``holdout_ratio`` cannot go below it on such
data. ``task_share`` (:func:`between_share` over the tasks) is the share that lies between the
tasks' means: the most that knowing the state without the action explains. A repeat whose jittered action is out of reach or whose simulation diverges is skipped
and counted.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import time
from typing import Any

import numpy as np

from garmentfw.types import GarmentCategory

__all__ = ["between_share", "main", "measure", "variance_shares"]

TERMS = ("delta_r_c", "delta_r_i", "delta_r_k", "delta_coverage")
"""The reward terms scored for every outcome."""


def variance_shares(groups: list[np.ndarray]) -> dict[str, float]:
    """Total and pooled within-group variance of one term, and their ratio.

    Args:
        groups: One array of outcomes per fling (groups with fewer than two are left out of
            the pooled variance, kept in the total).

    """
    values = np.concatenate(groups) if groups else np.zeros(0)
    total = float(values.var(ddof=1)) if values.size > 1 else float("nan")
    pairs = [(float(((g - g.mean()) ** 2).sum()), g.size - 1) for g in groups if g.size > 1]
    dof = sum(d for _, d in pairs)
    within = sum(s for s, _ in pairs) / dof if dof else float("nan")
    return {"total_var": total, "within_var": within,
            "share": within / total if total > 0 else float("nan")}


def between_share(groups: list[np.ndarray]) -> float:
    """Share of the total sum of squares that lies between the groups' means (0 to 1).

    With one group per task it is the most of a term's variance that a predictor knowing the
    state alone, not the action, can explain; the rest is the action's and the noise's.
    """
    values = np.concatenate(groups) if groups else np.zeros(0)
    if values.size < 2:
        return float("nan")
    grand = values.mean()
    total = float(((values - grand) ** 2).sum())
    between = sum(g.size * (g.mean() - grand) ** 2 for g in groups if g.size)
    return float(between / total) if total > 0 else float("nan")


def _jittered(action: Any, rng: np.random.Generator, jitter_m: float) -> Any:
    picks = np.array(action.picks_world, dtype=float)
    picks[:, :2] += rng.normal(0.0, jitter_m, size=(picks.shape[0], 2))
    return dataclasses.replace(action, picks_world=picks, picks_pixel=None, choice=None)


def measure(category: str = "long_sleeve", *, tasks: int = 10, flings: int = 3,
            repeats: int = 5, jitter_m: float = 0.003, seed: int = 0,
            progress: bool = True) -> dict[str, Any]:
    """Run the repeats; returns the JSON fields (per term, and every outcome)."""
    from tqdm import tqdm

    from garmentfw.core import seeded_rng
    from garmentfw.errors import SimulationError
    from garmentfw.metrics import pixel_area_map_m2
    from garmentfw.policies import RandomPolicy, RandomPolicyConfig
    from garmentfw.primitives import Fling
    from garmentfw.rewards import CIKReward, CoverageReward
    from garmentfw.tasks import dataset_dir, load_task_set, set_name
    from garmentfw.types import Difficulty, Split
    from garmentfw_sapien_cloth.simulator import SapienClothSimulator

    start = time.perf_counter()
    stored = load_task_set(dataset_dir() / set_name(category, Split.TEST, Difficulty.HARD))[:tasks]
    sim, fling = SapienClothSimulator(), Fling()
    cik, cov = CIKReward(), CoverageReward()
    outcomes: list[dict[str, Any]] = []
    skipped = 0
    pixel_m = float("nan")
    bar = tqdm(total=len(stored) * flings * repeats, desc=f"bench repeat {category}",
               disable=not progress, unit="fling")
    try:
        for t, task in enumerate(stored):
            rng = seeded_rng(seed, t)
            policy = RandomPolicy(RandomPolicyConfig(fling_probability=1.0))
            policy.reset(seed=int(rng.integers(2**31)))
            before = sim.reset(task)
            area = pixel_area_map_m2(before.camera)
            pixel_m = float(np.sqrt(area[area.shape[0] // 2, area.shape[1] // 2]))
            for f in range(flings):
                nominal = policy.act(before)
                for r in range(repeats):
                    action = nominal if r == 0 else _jittered(nominal, rng, jitter_m)
                    if r > 0 or f > 0:
                        before = sim.reset(task)
                    bar.update()
                    try:
                        result = fling.execute(sim, action)
                    except SimulationError:
                        result = None
                    if result is None or not result.reachable:
                        skipped += 1
                        continue
                    after = result.observation
                    terms = dict(cik(task, before, after)[1])
                    terms.update(cov(task, before, after)[1])
                    outcomes.append({"task": t, "fling": f, "repeat": r,
                                     **{k: round(float(terms[k]), 5) for k in TERMS}})
    finally:
        bar.close()
        sim.close()
    report: dict[str, Any] = {"category": category, "tasks": len(stored), "flings": flings,
                              "repeats": repeats, "jitter_m": jitter_m, "pixel_m": pixel_m,
                              "outcomes_kept": len(outcomes), "skipped": skipped}
    for term in TERMS:
        groups: dict[tuple[int, int], list[float]] = {}
        for row in outcomes:
            groups.setdefault((row["task"], row["fling"]), []).append(row[term])
        by_task: dict[int, list[float]] = {}
        for row in outcomes:
            by_task.setdefault(row["task"], []).append(row[term])
        report[term] = {**variance_shares([np.array(g) for g in groups.values()]),
                        "task_share": between_share([np.array(g) for g in by_task.values()])}
    report["wall_s"] = time.perf_counter() - start
    report["outcomes"] = outcomes
    return report


def main(argv: list[str]) -> int:
    """Entry point of ``garmentfw bench repeat``."""
    parser = argparse.ArgumentParser(prog="garmentfw bench repeat",
                                     description=(__doc__ or "").split("\n")[0])
    parser.add_argument("--category", default="long_sleeve",
                        choices=[c.value for c in GarmentCategory])
    parser.add_argument("--tasks", type=int, default=10, help="stored hard test tasks (default 10)")
    parser.add_argument("--flings", type=int, default=3, help="random flings per task (default 3)")
    parser.add_argument("--repeats", type=int, default=5,
                        help="outcomes per fling, the first as chosen (default 5)")
    parser.add_argument("--jitter-m", type=float, default=0.003,
                        help="standard deviation of each grasp point's move, metres (default 0.003)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    if min(args.tasks, args.flings) < 1 or args.repeats < 2 or args.jitter_m < 0:
        raise SystemExit("garmentfw bench repeat: error: --tasks and --flings must be >= 1, "
                         "--repeats >= 2 and --jitter-m >= 0")
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    report = measure(args.category, tasks=args.tasks, flings=args.flings, repeats=args.repeats,
                     jitter_m=args.jitter_m, seed=args.seed)
    if args.json:
        print(json.dumps(report))
        return 0
    print(f"{report['tasks']} tasks x {report['flings']} flings x {report['repeats']} repeats, "
          f"jitter {report['jitter_m']} m (pixel {report['pixel_m']:.4f} m), "
          f"{report['outcomes_kept']} outcomes, {report['skipped']} skipped, "
          f"{report['wall_s']:.0f} s")
    print(f"{'term':16s} {'total var':>10s} {'within var':>10s} {'within/total':>12s} {'between tasks':>13s}")
    for term in TERMS:
        row = report[term]
        print(f"{term:16s} {row['total_var']:10.5f} {row['within_var']:10.5f} {row['share']:12.3f} "
              f"{row['task_share']:13.3f}")
    return 0
