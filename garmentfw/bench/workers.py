"""``garmentfw bench workers [--json]``: environment steps per hour against the number of rollout workers.

For each policy (``--policy``; default the first registered value-map policy with a learner
by name, ``apsnet`` with the shipped plugins) and each worker count of ``--workers``
(default ``1,2``), ``N`` Ray rollout workers (one CPU and one compute thread each, the setting
of ``garmentfw train num_workers=N``) run ``--episodes-per-worker`` x ``N`` greedy training
episodes of ``train=<policy>_cpu`` (the plugin's cpu recipe) on the SAPIEN simulator (10 steps each, not
recorded; the policy's shipped ``cpu`` weights). Per count:

- ``env_steps_per_h``: environment steps per hour, timed from the first submitted episode
  (worker start-up included);
- ``speedup``: ``env_steps_per_h`` over the same policy's one-worker figure of this run
  (the peer); ``efficiency``: ``speedup / N``;
- ``hours_100k``: hours for the paper's 100,000 environment steps at that rate, the rollout
  side of a training run (the learner's share is in docs/performance.md).

A single worker is a Ray actor too, so that every count pays the same per-worker costs. Worker
counts above the machine's CPUs oversubscribe it: the figure then measures the machine, not
the scaling (the output says so).

Beside these greedy rollout rates, each policy's real training rate: ``garmentfw train`` of
its cpu recipe for ``--train-steps`` environment steps (default 500; 0 leaves it out) on the
largest worker count, from the shipped weights, epsilon from 0.1, every episode recorded and
the learner on the same cores; the rate counts the steps after the first 100 in the run's
``train_log.jsonl`` (:mod:`garmentfw.bench.profile`). ``--profile`` also prints that run's
step broken into its parts (worker: reset, decision with its masks / inputs / network /
select, primitive with its solver / render / IK, metrics, reward, record; driver: waiting,
transfer, the learner's update, push, log, checkpoint), in milliseconds per environment step.
"""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Sequence
from typing import Any

from garmentfw.bench.policy import env_steps_per_h, value_map_policies
from garmentfw.bench.profile import format_profile, profile_policy
from garmentfw.errors import ConfigError

__all__ = ["PAPER_ENV_STEPS", "main", "measure"]

PAPER_ENV_STEPS = 100_000
"""Environment steps of the paper's training runs."""
MIN_TRAIN_STEPS = 120
"""Fewest steps of a training run whose rate can be read (two 10-step episodes after step 100)."""


def measure(policies: Sequence[str] = (), workers: Sequence[int] = (1, 2), *,
            episodes_per_worker: int = 3, overrides: Sequence[str] = (),
            train_steps: int = 0) -> dict[str, Any]:
    """The benchmark's rows (see the module docstring); ``overrides`` change the recipe.

    ``train_steps`` > 0 adds each policy's training run (``training``: its rate and profile).
    No ``policies``: the first value-map policy with a learner by name.
    """
    if not policies:
        known = list(value_map_policies())
        if not known:
            raise ConfigError("no value-map policy with a learner is registered; install one "
                              "(garmentfw-apsnet) or give --policy NAME")
        policies = known[:1]
    if not workers or min(workers) < 1:
        raise ConfigError(f"--workers {','.join(map(str, workers))}: give worker counts >= 1, "
                          "e.g. --workers 1,2")
    counts = sorted(set(workers) | {1})
    rows: list[dict[str, Any]] = []
    training: list[dict[str, Any]] = []
    for name in policies:
        if train_steps > 0:
            training.append(profile_policy(name, train_steps, workers=max(counts),
                                           overrides=overrides))
        rates = {n: env_steps_per_h(name, episodes_per_worker * n, n, overrides, ray=True)
                 for n in counts}
        for n in counts:
            speedup = rates[n] / rates[1]
            rows.append({"policy": name, "workers": n, "episodes": episodes_per_worker * n,
                         "env_steps_per_h": rates[n], "speedup": speedup,
                         "efficiency": speedup / n, "hours_100k": PAPER_ENV_STEPS / rates[n]})
    return {"rows": rows, "training": training, "cpus": os.cpu_count(),
            "episodes_per_worker": episodes_per_worker}


def _print(result: dict[str, Any], *, profiles: bool) -> None:
    print(f"{'policy':16s}{'workers':>8s}{'episodes':>10s}{'steps/h':>10s}{'speedup':>9s}"
          f"{'efficiency':>12s}{'h/100k':>9s}")
    for row in result["rows"]:
        print(f"{row['policy']:16s}{row['workers']:8d}{row['episodes']:10d}"
              f"{row['env_steps_per_h']:10.0f}{row['speedup']:8.2f}x{row['efficiency']:12.2f}"
              f"{row['hours_100k']:9.1f}")
    for run in result["training"]:
        print(f"training {run['policy']:16s}{run['workers']:3d} workers"
              f"{run['env_steps_per_h']:10.0f} env steps/h after step 100 "
              f"({PAPER_ENV_STEPS / run['env_steps_per_h']:.1f} h for 100k steps)")
        if profiles:
            print()
            print(format_profile(run, f"{run['policy']} training"))
            print()
    cpus = result["cpus"] or 0
    if any(row["workers"] > cpus for row in result["rows"]):
        print(f"note: counts above this machine's {cpus} CPUs oversubscribe it")


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (``garmentfw bench workers``)."""
    parser = argparse.ArgumentParser(prog="garmentfw bench workers", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--policy", action="append", default=[],
                        help="measure this policy (repeatable; default: the first value-map policy)")
    parser.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    parser.add_argument("--episodes-per-worker", type=int, default=3,
                        help="timed episodes per worker (10 steps each)")
    parser.add_argument("--train-steps", type=int, default=500,
                        help="environment steps of each policy's training run (0: none)")
    parser.add_argument("--profile", action="store_true",
                        help="print each training run's step broken into its parts")
    parser.add_argument("overrides", nargs="*", help="recipe overrides (e.g. sim=fake task=fake)")
    args = parser.parse_args(argv)
    try:
        counts = [int(c) for c in args.workers.split(",") if c.strip()]
    except ValueError:
        raise ConfigError(f"--workers {args.workers!r}: give comma-separated integers, e.g. "
                          "--workers 1,2,4") from None
    if args.profile and args.train_steps <= 0:
        raise ConfigError("--profile reads a training run: give --train-steps > 100 (e.g. 500)")
    if 0 < args.train_steps < MIN_TRAIN_STEPS:  # the rate is read after step 100
        raise ConfigError(f"--train-steps {args.train_steps}: give 0 (no training run) or at "
                          f"least {MIN_TRAIN_STEPS}, e.g. 500")
    result = measure(args.policy, counts,
                     episodes_per_worker=max(1, args.episodes_per_worker), overrides=args.overrides,
                     train_steps=max(0, args.train_steps))
    if args.json:
        print(json.dumps(result))
    else:
        _print(result, profiles=args.profile)
    return 0
