"""``garmentfw bench runtime [--json]``: ONNX Runtime against eager torch at decision time.

For each registered value-map policy with a learner (``--policy`` to choose) and its shipped ``cpu`` weights, on the first observation of each of the first
``--tasks`` stored held-out test tasks (``task=stored``, rendered by ``--sim``, default the
SAPIEN simulator): the network's maps by eager torch and by ONNX Runtime on the same input,
one thread each (the setting of a rollout worker), and the greedy action each gives.

- ``network_ms_torch`` / ``network_ms_onnxruntime``: median ms of one decision's network
  pass; ``speedup``: their ratio (the peer is eager torch, measured in the same run);
- ``max_abs_diff``: the largest difference of the maps over all tasks (value units), against
  the tolerance :data:`garmentfw.valuemaps.runtime.ONNX_TOLERANCE`;
- ``same_actions``: tasks on which both choose the same primitive, transform and pixel.

The runtime is adopted (``policy.runtime=onnxruntime``, the default) only while every task
gives the same action and the maps agree within the tolerance; the command exits 1 otherwise.
"""

from __future__ import annotations

import argparse
import functools
import json
import statistics
from typing import Any

import torch

from garmentfw.bench.policy import _median_ms, value_map_policies
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind

__all__ = ["agreement", "main"]


def _choice(action: Any) -> tuple[str, tuple[int, ...]]:
    pixel = action.info.get("transformed_pixel")
    return str(action.kind), tuple(int(v) for v in (pixel if pixel is not None else ()))


def agreement(name: str, observations: list[Any], *, rounds: int = 3) -> dict[str, Any]:
    """Speed and agreement of the two runtimes for policy ``name`` on ``observations``."""
    from garmentfw.config import build
    from garmentfw.valuemaps.runtime import ONNX_TOLERANCE

    node = {"name": name, "checkpoint": "cpu", "threads": 1, "device": "cpu"}
    eager = build(ComponentKind.POLICY, {**node, "runtime": "torch"})
    onnx = build(ComponentKind.POLICY, {**node, "runtime": "onnxruntime"})
    worst, same = 0.0, 0
    torch_ms: list[float] = []
    onnx_ms: list[float] = []
    for observation in observations:
        batch = eager.inputs.decision_batch(observation, eager.device)
        a, b = eager.value_maps(observation), onnx.value_maps(observation)
        worst = max(worst, float((a - b).abs().max()))
        eager.reset(seed=0)
        onnx.reset(seed=0)
        same += _choice(eager.act(observation)) == _choice(onnx.act(observation))
        for policy, times in ((eager, torch_ms), (onnx, onnx_ms)):
            times.append(_median_ms(functools.partial(policy.evaluate, batch), rounds)[0])
    t, o = statistics.median(torch_ms), statistics.median(onnx_ms)
    return {"policy": name, "tasks": len(observations), "network_ms_torch": t,
            "network_ms_onnxruntime": o, "speedup": t / o, "max_abs_diff": worst,
            "tolerance": ONNX_TOLERANCE, "same_actions": same,
            "adopted": same == len(observations) and worst <= ONNX_TOLERANCE}


def observations(sim_name: str, tasks: int) -> list[Any]:
    """The first observation of each of the first ``tasks`` stored test tasks."""
    from garmentfw.config import build

    sampler = build(ComponentKind.TASK_SAMPLER, {"name": "stored"})
    sim = build(ComponentKind.SIMULATOR, {"name": sim_name})
    try:
        return [sim.reset(sampler[i]) for i in range(min(tasks, len(sampler)))]
    finally:
        sim.close()


def main(argv: list[str]) -> int:
    """Entry point of ``garmentfw bench runtime``; exit 1 when a policy's runtimes disagree."""
    parser = argparse.ArgumentParser(prog="garmentfw bench runtime", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--policy", action="append", default=[],
                        help="policy to measure (repeatable; default: every value-map policy)")
    parser.add_argument("--tasks", type=int, default=50, help="stored test tasks (default 50)")
    parser.add_argument("--sim", default="sapien_cloth", help="simulator that renders them")
    parser.add_argument("--rounds", type=int, default=3, help="timing repeats per task")
    args = parser.parse_args(argv)
    if args.tasks < 1:
        raise ConfigError(f"--tasks {args.tasks}: give at least 1")
    torch.set_num_threads(1)
    seen = observations(args.sim, args.tasks)
    rows = [agreement(name, seen, rounds=max(1, args.rounds))
            for name in args.policy or value_map_policies()]
    if args.json:
        print(json.dumps({"rows": rows, "sim": args.sim}))
    else:
        for row in rows:
            print(f"{row['policy']:14s} torch {row['network_ms_torch']:7.1f} ms  onnxruntime "
                  f"{row['network_ms_onnxruntime']:7.1f} ms  speedup {row['speedup']:.2f}x  "
                  f"max |diff| {row['max_abs_diff']:.2e} (tolerance {row['tolerance']:.0e})  "
                  f"same action {row['same_actions']}/{row['tasks']}")
    return 0 if all(row["adopted"] for row in rows) else 1
