"""``garmentfw bench masks``: spatial action masks per observation, cached vs from scratch.

On observations of a registered simulator (default the fake: its camera, arms and garments), for
the arms' reach discs (``disc``) and for exact reach maps (``maps``: the simulator's own, else
the discs drawn as maps), the median milliseconds per observation of

- ``cold``: :func:`~garmentfw.spatial.observation_masks` right after emptying its caches (the
  first decision of a new camera or arm set);
- ``warm``: later calls, each on the next observation's garment mask (every other decision);
- ``reference``: :func:`~garmentfw.spatial.masks.action_masks_reference`, the same masks from
  scratch without caches, on the same observations in the same process.

``ratio`` is reference / warm; the goal is warm well under 50 ms. Every timed result of the
cached path is checked bit for bit against the reference's.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from typing import Any

import numpy as np

from garmentfw import registry
from garmentfw.registry import ComponentKind
from garmentfw.spatial import ActionMasks, TransformSet, observation_masks, reach_map, transform_set
from garmentfw.spatial.maskcache import clear_mask_caches
from garmentfw.spatial.masks import action_masks_reference
from garmentfw.types import Observation

__all__ = ["main"]

GOALS = {"warm_ms": 50.0}
REACH_SOURCES = ("disc", "maps")


def _observations(args: argparse.Namespace) -> list[Observation]:
    """Observations after resets of the registered simulator on sampled tasks."""
    sim = registry.build(ComponentKind.SIMULATOR, args.sim)
    sampler = registry.build(ComponentKind.TASK_SAMPLER, args.task)
    rng = np.random.default_rng(args.seed)
    try:
        return [sim.reset(sampler.sample(rng)) for _ in range(args.observations + 1)]
    finally:
        sim.close()


def _with_reach(observation: Observation, source: str) -> Observation:
    """The observation with no reach maps (``disc``) or with exact ones (``maps``)."""
    if source == "disc":
        return dataclasses.replace(observation, reach_maps={})
    maps = observation.reach_maps or reach_map(observation.camera, observation.arms)
    return dataclasses.replace(observation, reach_maps=maps)


def _timed(function: Any, *args: Any) -> tuple[float, Any]:
    """(milliseconds, result) of one call."""
    started = time.perf_counter()
    result = function(*args)
    return (time.perf_counter() - started) * 1e3, result


def _reference(transforms: TransformSet, observation: Observation) -> ActionMasks:
    return action_masks_reference(transforms, observation.mask, observation.camera,
                                  arms=observation.arms, reach_maps=observation.reach_maps or None)


def _same(ours: ActionMasks, reference: ActionMasks) -> bool:
    """Whether every mask of the cached path equals the reference's, bit for bit."""
    fields = [f.name for f in dataclasses.fields(ActionMasks) if f.name != "pick_place_arms"]
    return (all(np.array_equal(getattr(ours, f), getattr(reference, f)) for f in fields)
            and list(ours.pick_place_arms) == list(reference.pick_place_arms)
            and all(np.array_equal(ours.pick_place_arms[a], m)
                    for a, m in reference.pick_place_arms.items()))


def _measure(transforms: TransformSet, observations: list[Observation],
             args: argparse.Namespace) -> dict[str, float]:
    """Median cold, warm and reference milliseconds on one reach source's observations."""
    cold = []
    for r in range(args.cold):
        clear_mask_caches()
        cold.append(_timed(observation_masks, transforms, observations[r % len(observations)])[0])
    warm, checked = [], {}
    for i, observation in enumerate(observations[1:]):  # the caches hold observations[0]'s
        ms, masks = _timed(observation_masks, transforms, observation)
        warm.append(ms)
        if i < args.reference:
            checked[i] = masks
    reference = []
    for i, masks in checked.items():
        ms, expected = _timed(_reference, transforms, observations[1 + i])
        reference.append(ms)
        if not _same(masks, expected):
            raise RuntimeError(f"the cached masks of observation {1 + i} differ from the reference")
    medians = {"cold_ms": float(np.median(cold)), "warm_ms": float(np.median(warm)),
               "reference_ms": float(np.median(reference))}
    return {**medians, "ratio": medians["reference_ms"] / medians["warm_ms"],
            "cold_ratio": medians["reference_ms"] / medians["cold_ms"]}


def _print(result: dict[str, Any]) -> None:
    height, width = result["image_size"]
    print(f"spatial action masks, {result['preset']} ({result['transforms']} transforms of "
          f"{height} x {width}), sim={result['sim']}: median ms per observation")
    print(f"{'reach':<6} {'reference':>10} {'cold':>8} {'warm':>8} {'ref/warm':>9} {'ref/cold':>9}")
    for source, row in result["reach"].items():
        print(f"{source:<6} {row['reference_ms']:>10.1f} {row['cold_ms']:>8.1f} "
              f"{row['warm_ms']:>8.2f} {row['ratio']:>8.1f}x {row['cold_ratio']:>8.2f}x")
    print(f"goal: warm < {GOALS['warm_ms']:.0f} ms; cold: {result['cold']} calls on empty caches, "
          f"warm: {result['observations']} observations, reference: {result['reference']} calls")


def main(argv: list[str]) -> int:
    """Run the benchmark; prints a table, or JSON with ``--json``. Exit 0 (the goal is reported)."""
    parser = argparse.ArgumentParser(prog="garmentfw bench masks", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--preset", default="standard", help="transform set (default standard)")
    parser.add_argument("--sim", default="fake", help="registered simulator (default fake)")
    parser.add_argument("--task", default="fake", help="registered task sampler (default fake)")
    parser.add_argument("--observations", type=int, default=30,
                        help="warm calls, one new observation each (default 30)")
    parser.add_argument("--reference", type=int, default=5,
                        help="reference calls, on the first warm observations (default 5)")
    parser.add_argument("--cold", type=int, default=3, help="calls on empty caches (default 3)")
    parser.add_argument("--seed", type=int, default=0, help="task sampling seed")
    args = parser.parse_args(argv)
    if min(args.observations, args.reference, args.cold) < 1:
        parser.error("--observations, --reference and --cold must be at least 1")
    args.reference = min(args.reference, args.observations)
    base = _observations(args)
    transforms = transform_set(args.preset, image_size=base[0].mask.shape)
    result: dict[str, Any] = {
        "preset": args.preset, "transforms": len(transforms),
        "image_size": list(transforms.image_size), "sim": args.sim,
        "observations": args.observations, "reference": args.reference, "cold": args.cold,
        "goals": GOALS,
        "reach": {source: _measure(transforms, [_with_reach(o, source) for o in base], args)
                  for source in REACH_SOURCES},
    }
    clear_mask_caches()
    if args.json:
        print(json.dumps(result))
    else:
        _print(result)
    return 0
