"""``garmentfw bench unfold [--json] [--category C]``: what the privileged shoulder fling achieves.

Three measurements on the SAPIEN simulator with the default primitives:

- every stored hard test task of the category, once each, in order: the scripted expert's
  fling by the two shoulder keypoints (their own particles grasped; the waist or top corners
  for garments without shoulders), coverage after one fling and after up to three (flinging
  again while below 0.9; a fling out of the arms' reach is preceded by the expert's recentring
  pick-and-place);
- the easy test tasks of the category (the flat garment perturbed by one small drag,
  ``make_task(category, "test", i, difficulty="easy")``): coverage before and after one fling;
- the pick-and-place corner moves of the accuracy test (:func:`corner_moves`): the share that
  ends within 2 cm of its place point.

A fling whose cloth simulation diverges counts in ``diverged`` and its task keeps the
coverage it had before.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import time
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from garmentfw.errors import SimulationError
from garmentfw.types import (
    Difficulty,
    GarmentCategory,
    Observation,
    PrimitiveAction,
    PrimitiveKind,
    Split,
    TaskSpec,
)

if TYPE_CHECKING:
    from garmentfw.primitives import FlingConfig
    from garmentfw_sapien_cloth.simulator import SapienClothSimulator

__all__ = ["corner_move_error", "corner_moves", "main", "measure"]

REFLING_BELOW = 0.9
"""Coverage below which the expert flings again (``cov_3flings``)."""
FLINGS = 3
"""Most flings per hard task."""


def _coverage(observation: Observation) -> float:
    from garmentfw.metrics import coverage

    assert observation.target is not None
    return float(coverage(observation.mask, observation.camera, observation.target.flat_area_m2))


def _flings(sim: SapienClothSimulator, task: TaskSpec, fling: FlingConfig, count: int,
            refling_below: float) -> tuple[list[float], bool]:
    """Coverage before and after each of up to ``count`` expert flings; and whether it diverged."""
    from garmentfw.policies import ScriptedPolicy, ScriptedPolicyConfig
    from garmentfw.primitives import Fling, PickPlace

    policy = ScriptedPolicy(ScriptedPolicyConfig(flings=1, refling_below_coverage=refling_below,
                                                 max_flings=count))
    policy.reset(seed=task.seed)
    primitives: dict[PrimitiveKind, Fling | PickPlace] = {
        PrimitiveKind.FLING: Fling(fling), PrimitiveKind.PICK_PLACE: PickPlace()}
    observation = sim.reset(task)
    curve = [_coverage(observation)]
    for _ in range(count + policy.config.max_recentres):
        if len(curve) > count or (len(curve) > 1 and curve[-1] >= refling_below):
            break
        action = policy.act(observation)
        if action.kind != PrimitiveKind.FLING and not action.info.get("recentre"):
            break  # the expert would place keypoints now: no fling left for it
        try:
            observation = primitives[action.kind].execute(sim, action).observation
        except SimulationError:
            return curve, True
        if action.kind == PrimitiveKind.FLING:
            curve.append(_coverage(observation))
    return curve, False


def corner_moves() -> Iterator[tuple[float, tuple[int, int], tuple[float, float]]]:
    """The 32 towel corner moves of the pick-and-place accuracy test.

    Each is (stiffness, corner sign, move (x, y) in metres): folds of 20 and 15 cm, pulls of
    10 cm out and diagonally, at four stiffnesses, two corners.
    """
    for move in ((-0.2, 0.0), (-0.15, 0.0), (0.1, 0.0), (0.1, 0.1)):
        for stiffness in (0.0, 0.85, 0.9, 0.95):
            for sign in ((1, 1), (-1, -1)):
                yield stiffness, sign, move


def corner_move_error(sim: SapienClothSimulator, stiffness: float, sign: tuple[int, int],
                      move_m: tuple[float, float]) -> float:
    """The distance (m) of a flat towel's corner from its place point after a default move.

    The corner picked by ``sign`` is moved by ``move_m`` (mirrored by ``sign``: -x folds it
    inwards) with the default pick-and-place, and the towel settles.
    """
    from garmentfw.garments import build_mesh, default_spec
    from garmentfw.primitives import PickPlace

    spec = default_spec("towel")
    task = TaskSpec(task_id="towel/flat/0", seed=0, garment=spec, stiffness=stiffness,
                    initial_positions=build_mesh(spec).rest_positions)
    observation = sim.reset(task)
    assert observation.state is not None
    positions = observation.state.particle_positions
    corner = int(np.argmax(sign[0] * positions[:, 0] + sign[1] * positions[:, 1]))
    pick = positions[corner].astype(float)
    place = pick + np.array([move_m[0] * sign[0], move_m[1] * sign[1], 0.0])
    place[2] = 0.0
    result = PickPlace().execute(sim, PrimitiveAction(
        kind=PrimitiveKind.PICK_PLACE, picks_world=pick[None], places_world=place[None]))
    if not result.reachable or sum(result.info["grasped"].values()) == 0:
        raise RuntimeError(f"corner move {sign} {move_m} was not carried out: {result.info}")
    assert result.observation.state is not None
    final = result.observation.state.particle_positions[corner]
    return float(np.linalg.norm(final[:2] - place[:2]))


def measure(category: str = "long_sleeve", *, hard: int | None = None, easy: int = 50,
            folds: bool = True, fling: FlingConfig | None = None,
            progress: bool = True) -> dict[str, Any]:
    """Run the three measurements; returns the JSON fields (and the per-task curves).

    Args:
        category: Garment category of the stored hard and the easy test tasks.
        hard: How many stored hard tasks (None: all, in order).
        easy: How many easy test tasks.
        folds: Also measure the pick-and-place corner moves (towel; the same for any category).
        fling: Fling settings (the defaults if None).
        progress: Show a progress bar on stderr.

    """
    from tqdm import tqdm

    from garmentfw.primitives import FlingConfig
    from garmentfw.tasks import dataset_dir, load_task_set, make_task, set_name
    from garmentfw_sapien_cloth.simulator import SapienClothSimulator

    fling = fling or FlingConfig()
    start = time.perf_counter()
    stored = load_task_set(dataset_dir() / set_name(category, Split.TEST, Difficulty.HARD))[:hard]
    sim = SapienClothSimulator()
    diverged = 0
    curves, flat = [], []
    moves = list(corner_moves()) if folds else []
    bar = tqdm(total=len(stored) + easy + len(moves), desc=f"bench unfold {category}",
               disable=not progress, unit="task")
    try:
        for task in stored:
            curve, failed = _flings(sim, task, fling, FLINGS, REFLING_BELOW)
            curves.append(curve + [curve[-1]] * (FLINGS + 1 - len(curve)))
            diverged += failed
            bar.update()
        for index in range(easy):
            curve, failed = _flings(sim, make_task(category, Split.TEST, index,
                                                   difficulty=Difficulty.EASY),
                                    fling, 1, refling_below=0.0)
            flat.append((curve[0], curve[-1]))
            diverged += failed
            bar.update()
        errors = []
        for move in moves:
            errors.append(corner_move_error(sim, *move))
            bar.update()
    finally:
        bar.close()
        sim.close()
    c, f = np.array(curves).reshape(-1, FLINGS + 1), np.array(flat).reshape(-1, 2)
    return {
        "category": category,
        "tasks": len(stored),
        "easy_tasks": easy,
        "cov_initial": float(c[:, 0].mean()) if len(c) else None,
        "cov_1fling": float(c[:, 1].mean()) if len(c) else None,
        "cov_3flings": float(c[:, -1].mean()) if len(c) else None,
        "flat_before": float(f[:, 0].mean()) if len(f) else None,
        "flat_after": float(f[:, 1].mean()) if len(f) else None,
        "flat_worse": int((f[:, 1] < f[:, 0] - 0.02).sum()),
        "fold_within_2cm": float(np.mean(np.array(errors) < 0.02)) if errors else None,
        "fold_median_m": float(np.median(errors)) if errors else None,
        "diverged": diverged,
        "wall_s": time.perf_counter() - start,
        "curves": c.round(4).tolist(),
        "flat": f.round(4).tolist(),
    }


def _fling_config(overrides: list[str]) -> FlingConfig:
    from garmentfw.primitives import FlingConfig

    numeric = sorted(f.name for f in dataclasses.fields(FlingConfig)
                     if f.type in ("float", "float | None"))
    values: dict[str, Any] = {}
    for item in overrides:
        key, sep, value = item.partition("=")
        try:
            if not sep or key not in numeric:
                raise ValueError(key)
            values[key] = float(value)
        except ValueError:
            raise SystemExit(f"garmentfw bench unfold: error: --fling {item!r}: give FIELD=NUMBER "
                             f"with a numeric FlingConfig field ({', '.join(numeric)})") from None
    return FlingConfig(**values)


def main(argv: list[str]) -> int:
    """Entry point of ``garmentfw bench unfold``."""
    parser = argparse.ArgumentParser(prog="garmentfw bench unfold",
                                     description=__doc__.split("\n")[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--category", default="long_sleeve",
                        choices=[c.value for c in GarmentCategory], help="garment category")
    parser.add_argument("--tasks", type=int, default=None,
                        help="only the first N stored hard tasks (default: all 50)")
    parser.add_argument("--easy", type=int, default=50, help="easy test tasks (default 50)")
    parser.add_argument("--no-folds", action="store_true", help="skip the corner moves")
    parser.add_argument("--fling", action="append", default=[], metavar="FIELD=VALUE",
                        help="override a FlingConfig field (repeatable), e.g. swing_speed_m_s=1.2")
    parser.add_argument("--curves", action="store_true", help="keep per-task curves in the JSON")
    args = parser.parse_args(argv)
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    result = measure(args.category, hard=args.tasks, easy=args.easy, folds=not args.no_folds,
                     fling=_fling_config(args.fling), progress=not args.json)
    if not args.curves:
        result.pop("curves"), result.pop("flat")
    if args.json:
        print(json.dumps({k: round(v, 4) if isinstance(v, float) else v for k, v in result.items()}))
        return 0
    for key, value in result.items():
        print(f"{key:16s} {value:.3f}" if isinstance(value, float) else f"{key:16s} {value}")
    return 0
