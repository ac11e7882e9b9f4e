"""``garmentfw bench policy [--json]``: where one decision and one learner step of each learned policy spend time.

Every registered value-map policy (a policy whose config is a
:class:`garmentfw.valuemaps.ValueMapConfig` and that has a learner of the same name: APS-Net,
FlingBot, Cloth Funnels, ...) is measured on an observation of a flat long sleeve
(``garmentfw.spatial.demo.garment_observation``, the default top-down 128 x 128 camera and the
two arms), after one warm-up decision (the mask caches filled, the kernels chosen):

- ``decision_ms``: one greedy decision of the ``cpu`` preset, median of ``--rounds``;
  ``breakdown_ms`` splits it into ``masks`` (the spatial action masks of its transform set),
  ``inputs`` (the images under its transforms), ``network`` (all its maps) and ``select``
  (weighting, masking, argmax, decoding, AOM);
- ``network_ratio``: ``baseline_unet_ms`` / its network. The baseline is a plain
  full-resolution UNet with channels 16-32-64-128, one encoder and one decoder, on 80 images
  (channels-last), the reference the APS-Net issue measured at about 1.1 s;
- ``decision_ms_paper_preset``: one decision of the ``paper`` preset on ``paper_device`` (CUDA
  when present; on a CPU tens of seconds, ``--no-paper`` skips it);
- ``update_ms``: one learner step of the cpu preset on a batch of 32 synthetic transitions;
- ``env_steps_per_h``: environment steps per hour of ``--rollout-workers`` Ray rollout workers
  (default 2) running ``--rollout-episodes`` training episodes (default 4, 10 steps each) of
  ``train=<policy>_cpu`` (the plugin's cpu recipe) on the SAPIEN simulator with the shipped ``cpu`` weights
  (fresh ones when none are shipped), greedy, not recorded; timed from the first submitted
  episode (worker start-up included), so a short measurement reads low. ``--rollout-episodes
  0`` skips it (null).

p&p and S-fling are APS-Net with one primitive masked out: their decisions cost APS-Net's.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from garmentfw import registry
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind
from garmentfw.spatial import select_action
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import Observation
from garmentfw.valuemaps import ValueMapConfig, ValueMapFitter, ValueMapPolicy

__all__ = ["PlainUNet", "env_steps_per_h", "main", "measure", "value_map_policies"]

GOAL_DECISION_MS = 500.0
"""The cpu presets' goal for one decision on two CPU cores."""


class PlainUNet(nn.Module):
    """The reference: a full-resolution UNet (one encoder, one decoder, one output map)."""

    def __init__(self, in_channels: int = 4, widths: tuple[int, ...] = (16, 32, 64, 128)) -> None:
        super().__init__()

        def conv(cin: int, cout: int, stride: int = 1) -> nn.Sequential:
            return nn.Sequential(nn.Conv2d(cin, cout, 3, stride, 1, bias=False),
                                 nn.GroupNorm(1, cout), nn.ReLU(inplace=True))

        self.stem = conv(in_channels, widths[0])
        self.down = nn.ModuleList(conv(widths[i], widths[i + 1], 2) for i in range(len(widths) - 1))
        self.up = nn.ModuleList(conv(widths[i + 1] + widths[i], widths[i])
                                for i in reversed(range(len(widths) - 1)))
        self.head = nn.Conv2d(widths[0], 1, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """(B, C, H, W) -> (B, 1, H, W)."""
        skips = [self.stem(x)]
        for layer in self.down:
            skips.append(layer(skips[-1]))
        y = skips.pop()
        for layer in self.up:
            skip = skips.pop()
            y = nn.functional.interpolate(y, size=skip.shape[-2:], mode="bilinear", align_corners=False)
            y = layer(torch.cat([y, skip], 1))
        return self.head(y)


def value_map_policies() -> dict[str, type[ValueMapConfig]]:
    """Name -> config class of every registered value-map policy that has a learner."""
    learners = registry.components(ComponentKind.LEARNER)
    out: dict[str, type[ValueMapConfig]] = {}
    for name, registered in registry.components(ComponentKind.POLICY).items():
        config = registered.factory.config
        if isinstance(config, type) and issubclass(config, ValueMapConfig) and name in learners:
            out[name] = config
    return out


def _median_ms(function: Callable[[], Any], rounds: int) -> tuple[float, Any]:
    times, result = [], None
    for _ in range(rounds):
        start = time.perf_counter()
        result = function()
        times.append(1000.0 * (time.perf_counter() - start))
    return statistics.median(times), result


def _decision(policy: ValueMapPolicy, observation: Observation, rounds: int) -> dict[str, Any]:
    """Median ms of a whole decision and of its four parts."""
    policy.act(observation)  # warm-up: mask caches, kernel choice
    total, _ = _median_ms(lambda: policy.act(observation), rounds)
    decider: ValueMapPolicy = policy
    masks_ms, masks = _median_ms(lambda: decider.masks(observation), rounds)
    inputs_ms, batch = _median_ms(
        lambda: decider.inputs.decision_batch(observation, decider.device), rounds)
    network_ms, raw = _median_ms(lambda: decider.evaluate(batch), rounds)  # policy.runtime
    shoulders = decider.shoulders_px(observation)
    select_ms, _ = _median_ms(lambda: select_action(
        decider.transforms, observation, decider.combine(raw), masks=masks,
        shoulders_px=shoulders), rounds)
    return {"total": total, "masks": masks_ms, "inputs": inputs_ms, "network": network_ms,
            "select": select_ms}


def _update_ms(learner: ValueMapFitter, rounds: int) -> float:
    """Median ms of one learner step on 32 synthetic stored transitions."""
    from garmentfw.camera import top_down_camera
    from garmentfw.learning import KINDS

    rng = np.random.default_rng(0)
    camera = top_down_camera()
    b, size = 32, 128
    batch = {
        "rgb": rng.integers(0, 256, (b, size, size, 3), dtype=np.uint8),
        "depth": np.full((b, size, size), float(camera.world_from_camera[2, 3]), np.float32)
        - rng.random((b, size, size), dtype=np.float32) * 0.05,
        "mask": rng.random((b, size, size)) > 0.5,
        "intrinsics": np.repeat(camera.intrinsics[None], b, 0),
        "world_from_camera": np.repeat(camera.world_from_camera[None], b, 0),
        "kind": rng.choice([KINDS.index(k) for k in learner.kinds], b).astype(np.int8),
        "transform_index": rng.integers(0, len(learner.transforms), b).astype(np.int32),
        "pixel": rng.integers(0, size, (b, 2)).astype(np.int32),
        **{f"term.{term}": rng.normal(0, 0.05, b).astype(np.float32) for term in learner.terms},
    }
    learner.update(batch)
    ms, _ = _median_ms(lambda: learner.update(batch), rounds)
    return ms


def env_steps_per_h(name: str, episodes: int, workers: int, overrides: Sequence[str] = (), *,
                    ray: bool | None = None) -> float:
    """Environment steps per hour of ``workers`` rollout workers over ``episodes`` episodes.

    The episodes are those of the policy ``name``'s cpu training recipe; ``overrides`` change
    it (e.g. ``sim=fake``). ``ray`` runs the workers as Ray actors (one CPU and one compute
    thread each); by default only ``workers > 1`` does, one worker running in this process.
    """
    from omegaconf import OmegaConf

    from garmentfw.config import build
    from garmentfw.config.recipes import compose_recipe
    from garmentfw.core import seeded_rng
    from garmentfw.learning.rollouts import Job, LocalRollouts, RayRollouts

    cfg = compose_recipe("config", [f"+train={name}_cpu", "recorder=none", f"num_workers={workers}",
                                    *overrides])
    resolved = {str(k): v for k, v in dict(OmegaConf.to_container(cfg, resolve=True)).items()}  # type: ignore[arg-type]
    try:
        policy = build(ComponentKind.POLICY, {**resolved["policy"], "checkpoint": "cpu"})
    except ConfigError:  # nothing shipped yet: fresh weights decide as fast
        policy = build(ComponentKind.POLICY, resolved["policy"])
    weights = policy.network.state_dict()
    resolved["policy"] = {**resolved["policy"], "explore": True}
    sampler = build(ComponentKind.TASK_SAMPLER, cfg.task)
    with tempfile.TemporaryDirectory(prefix="garmentfw-bench-") as folder:
        on_ray = workers > 1 if ray is None else ray
        rollouts = (RayRollouts(resolved, Path(folder), 0.0, workers) if on_ray
                    else LocalRollouts(resolved, Path(folder), 0.0))

        def submit(index: int) -> None:  # greedy: past the exploration schedule
            rollouts.submit(Job(index=index, task=sampler.sample(seeded_rng(0, index)), seed=0,
                                env_steps=10**9), weights)

        try:
            started, steps, submitted = time.perf_counter(), 0, 0
            while submitted < min(episodes, rollouts.slots):
                submit(submitted)
                submitted += 1
            while rollouts.pending():
                steps += len(rollouts.next().transitions)
                if submitted < episodes:
                    submit(submitted)
                    submitted += 1
            return steps / (time.perf_counter() - started) * 3600.0
        finally:
            rollouts.close()


def _measure_one(name: str, config: type[ValueMapConfig], observation: Observation, *,
                 rounds: int, paper: bool, baseline_ms: float, rollout_episodes: int,
                 rollout_workers: int) -> dict[str, Any]:
    policy = registry.build(ComponentKind.POLICY, name, config())
    cpu = _decision(policy, observation, rounds)
    learner = registry.build(ComponentKind.LEARNER, name, config())
    result: dict[str, Any] = {
        "decision_ms": cpu["total"],
        "breakdown_ms": {k: round(cpu[k], 2) for k in ("masks", "inputs", "network", "select")},
        "transforms": len(policy.transforms),
        "network_ratio": baseline_ms / cpu["network"],
        "update_ms": _update_ms(learner, rounds) if isinstance(learner, ValueMapFitter) else None,
        "decision_ms_paper_preset": None,
        "paper_device": None,
        "env_steps_per_h": (env_steps_per_h(name, rollout_episodes, rollout_workers)
                            if rollout_episodes else None),
    }
    if paper and "preset" in config.__dataclass_fields__:
        paper_config = dataclasses.replace(config(), preset="paper")  # type: ignore[call-arg]
        paper_policy = registry.build(ComponentKind.POLICY, name, paper_config)
        paper_policy.act(observation)
        result["decision_ms_paper_preset"], _ = _median_ms(lambda: paper_policy.act(observation), 1)
        result["paper_device"] = str(paper_policy.device)
    return result


def measure(*, rounds: int = 5, paper: bool = True, rollout_episodes: int = 4,
            rollout_workers: int = 2, policies: Sequence[str] = ()) -> dict[str, Any]:
    """The benchmark's fields (see the module docstring), for ``policies`` (default: all)."""
    known = value_map_policies()
    unknown = sorted(set(policies) - set(known))
    if unknown:
        raise ConfigError(f"--policy {', '.join(unknown)}: not a registered value-map policy "
                          f"with a learner; known: {', '.join(known) or 'none'}")
    chosen = {name: known[name] for name in (policies or known)}
    observation = garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))
    baseline = PlainUNet().eval().to(memory_format=torch.channels_last)  # type: ignore[call-overload]
    images = torch.rand(80, 4, 128, 128).contiguous(memory_format=torch.channels_last)
    with torch.inference_mode():
        baseline(images)
        baseline_ms, _ = _median_ms(lambda: baseline(images), max(1, rounds // 2))
    return {
        "policies": {name: _measure_one(name, config, observation, rounds=rounds, paper=paper,
                                        baseline_ms=baseline_ms, rollout_episodes=rollout_episodes,
                                        rollout_workers=rollout_workers)
                     for name, config in chosen.items()},
        "baseline_unet_ms": baseline_ms,
        "rollout_workers": rollout_workers if rollout_episodes else None,
        "threads": torch.get_num_threads(),
        "goal_decision_ms": GOAL_DECISION_MS,
    }


def _print(result: dict[str, Any]) -> None:
    for name, row in result["policies"].items():
        print(f"== {name} ({row['transforms']} transforms)")
        for key, value in row.items():
            text = f"{value:.1f}" if isinstance(value, float) else str(value)
            if key == "decision_ms":
                verdict = "meets" if value <= GOAL_DECISION_MS else "misses"
                text += f"   goal <= {GOAL_DECISION_MS:g} ({verdict}; {value / GOAL_DECISION_MS:.2f}x)"
            print(f"  {key:26s}{text}")
    for key in ("baseline_unet_ms", "rollout_workers", "threads"):
        value = result[key]
        print(f"{key:28s}{value:.1f}" if isinstance(value, float) else f"{key:28s}{value}")


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (``garmentfw bench policy``)."""
    parser = argparse.ArgumentParser(prog="garmentfw bench policy", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--policy", action="append", default=[],
                        help="measure this policy only (repeatable; default: every value-map policy)")
    parser.add_argument("--rounds", type=int, default=5, help="timed repetitions (median)")
    parser.add_argument("--no-paper", action="store_true", help="skip the paper-size presets")
    parser.add_argument("--rollout-episodes", type=int, default=4,
                        help="episodes timed for env_steps_per_h (0 skips it)")
    parser.add_argument("--rollout-workers", type=int, default=2, help="rollout workers for it")
    args = parser.parse_args(argv)
    result = measure(rounds=max(1, args.rounds), paper=not args.no_paper,
                     rollout_episodes=max(0, args.rollout_episodes),
                     rollout_workers=max(1, args.rollout_workers), policies=args.policy)
    if args.json:
        print(json.dumps(result))
    else:
        _print(result)
    return 0
