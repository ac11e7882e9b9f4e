"""``garmentfw bench fold [--json]``: the fold motion against its ideal fold, on flat garments.

For each category of ``--category`` (default long sleeve, pants, skirt), the garments of the
first ``--tasks`` stored test tasks lie flat in their canonical pose on the SAPIEN simulator
(``--rig``, default the free pickers) and are folded by the heuristic folder with the
simulator's keypoints, once with the fold step's configured motion (``fold_step`` defaults,
changed by ``--set FIELD=VALUE``; ``--sim FIELD=VALUE`` changes the simulator for both) and
once with the straight carry of the peer (lift, carry at
``lift_height_m``, lower: ``arc_height_ratio=0`` and the older release, ``place_offset_m``
0.02 m, no slow approach), in the same process. Each fold is scored against the garment's
ideal fold (:func:`garmentfw.folding.ideal.ideal_fold`, aligned over its symmetries and mirror):

- ``success``: share of folds whose top-down mask has an IoU above 0.8 with the ideal fold's
  (the paper's real-world criterion); ``iou``: the mean IoU;
- ``particle_success``: share within 0.03 m of mean particle distance; ``distance_m``: the mean;
- ``reachable``: share of folds whose every step the rig could follow.

Where a fold lands is close to chaotic (a few millimetres at the grasp change the layers), so
compare the two motions on the same tasks, not one task's numbers.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
from collections.abc import Sequence
from typing import Any

from tqdm import tqdm

from garmentfw.errors import ConfigError

__all__ = ["PEER", "fold_scores", "main"]

PEER: dict[str, Any] = {"arc_height_ratio": 0.0, "place_offset_m": 0.02, "approach_m": 0.0}
"""The straight carry the configured motion is compared with (``FoldStepConfig`` fields)."""
CATEGORIES = ("long_sleeve", "pants", "skirt")


def _value(text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def _overrides(items: Sequence[str], config: type, flag: str, what: str) -> dict[str, Any]:
    fields = {f.name for f in dataclasses.fields(config)}
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or key not in fields:
            raise ConfigError(f"{flag} {item!r}: give FIELD=VALUE with a {what} field "
                              f"({', '.join(sorted(fields))})")
        out[key] = _value(value)
    return out


def fold_scores(category: str, tasks: int, rig: str, configs: dict[str, Any],
                sim_fields: dict[str, Any] | None = None) -> dict[str, dict[str, float]]:
    """Motion name -> the benchmark's fields over the flat garments of ``tasks`` stored test tasks."""
    from garmentfw.folding import HeuristicFolder, folded_target
    from garmentfw.folding.evaluation import ideal_target
    from garmentfw.garments import build_mesh
    from garmentfw.primitives import FoldStep
    from garmentfw.tasks import make_task
    from garmentfw.types import TaskSpec
    from garmentfw_sapien_cloth.config import RigKind, SapienClothConfig
    from garmentfw_sapien_cloth.simulator import SapienClothSimulator

    sim = SapienClothSimulator(SapienClothConfig(rig=RigKind(rig), **(sim_fields or {})))
    scores: dict[str, list[tuple[float, float, bool]]] = {name: [] for name in configs}
    try:
        for index in tqdm(range(tasks), desc=f"fold {category}", unit="task", disable=None):
            garment = make_task(category, "test", index).garment
            mesh = build_mesh(garment)
            flat = TaskSpec(task_id=f"{category}/flat/{index}", seed=index, garment=garment,
                            initial_positions=mesh.rest_positions)
            ideal = None
            for name, config in configs.items():
                outcome = folded_target(sim, flat, HeuristicFolder(), FoldStep(config),
                                        flat_positions=mesh.rest_positions)
                if ideal is None:  # the plan is the same for every motion
                    ideal = ideal_target(sim.reset(flat), outcome.steps, thickness_m=mesh.layer_gap_m)
                score = ideal.score(outcome.positions)
                scores[name].append((score.iou, score.distance_m, all(outcome.reachable)))
    finally:
        sim.close()
    return {name: {"success": statistics.fmean(i > 0.8 for i, _, _ in rows),
                   "iou": statistics.fmean(i for i, _, _ in rows),
                   "particle_success": statistics.fmean(d < 0.03 for _, d, _ in rows),
                   "distance_m": statistics.fmean(d for _, d, _ in rows),
                   "reachable": statistics.fmean(r for _, _, r in rows)}
            for name, rows in scores.items()}


def main(argv: list[str]) -> int:
    """Entry point of ``garmentfw bench fold``."""
    from garmentfw.primitives.config import FoldStepConfig

    parser = argparse.ArgumentParser(prog="garmentfw bench fold", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--tasks", type=int, default=10, help="stored test tasks per category")
    parser.add_argument("--category", action="append", default=[], help="repeatable; default all three")
    parser.add_argument("--rig", default="pickers", help="ur5 or pickers (default pickers)")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        help="change a field of the configured motion (repeatable)")
    parser.add_argument("--sim", action="append", default=[], metavar="FIELD=VALUE",
                        help="change a field of the simulator for both motions (repeatable)")
    args = parser.parse_args(argv)
    if args.tasks < 1:
        raise ConfigError(f"--tasks {args.tasks}: give at least 1")
    from garmentfw_sapien_cloth.config import SapienClothConfig

    configured = FoldStepConfig(**_overrides(args.set, FoldStepConfig, "--set", "fold_step"))
    sim_fields = _overrides(args.sim, SapienClothConfig, "--sim", "sim")
    configs = {"configured": configured, "straight": dataclasses.replace(configured, **PEER)}
    result: dict[str, Any] = {"rig": args.rig, "tasks": args.tasks, "sim": sim_fields,
                              "configured": {k: v for k, v in dataclasses.asdict(configured).items()
                                             if k in {"arc_height_ratio", "place_offset_m", "approach_m",
                                                      "approach_speed_m_s", "move_speed_m_s"}},
                              "categories": {}}
    for category in args.category or CATEGORIES:
        result["categories"][category] = fold_scores(category, args.tasks, args.rig, configs, sim_fields)
    if args.json:
        print(json.dumps(result))
        return 0
    print(f"rig {args.rig}, {args.tasks} flat garments per category; configured {result['configured']}")
    print("| category | motion | success (IoU > 0.8) | IoU | particle success | distance (m) | reachable |")
    print("|---|---|---|---|---|---|---|")
    for category, rows in result["categories"].items():
        for name, r in rows.items():
            print(f"| {category} | {name} | {r['success']:.2f} | {r['iou']:.3f} | "
                  f"{r['particle_success']:.2f} | {r['distance_m']:.3f} | {r['reachable']:.2f} |")
    return 0
