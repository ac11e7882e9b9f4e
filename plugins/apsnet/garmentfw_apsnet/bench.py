"""``garmentfw bench policy [--json]``: where one APS-Net decision and one learner step spend time.

On an observation of a flat long sleeve (``garmentfw.spatial.demo.garment_observation``, the
default top-down 128 x 128 camera and the two arms), after one warm-up decision (the mask
caches filled, the kernels chosen):

- ``decision_ms_cpu_preset``: one greedy decision of the ``cpu`` preset, median of
  ``--rounds``; ``breakdown_ms`` splits it into ``masks`` (80 spatial action masks), ``inputs``
  (masked RGB-D under the 80 transforms), ``network`` (three encoders x two decoders) and
  ``select`` (weighting, masking, argmax, decoding, AOM);
- ``baseline_unet_ms``: a plain full-resolution UNet with channels 16-32-64-128, one encoder and
  one decoder, on the same 80 images (channels-last), the reference the issue measured at
  about 1.1 s; ``network_ratio`` = baseline / the cpu preset's network (all six maps);
- ``decision_ms_paper_preset``: one decision of the ``paper`` preset on ``paper_device`` (CUDA
  when present; on this CPU about half a minute, ``--no-paper`` skips it);
- ``update_ms``: one learner step of the cpu preset on a batch of 32 stored transitions;
- ``env_steps_per_h``: environment steps per hour of ``--rollout-workers`` Ray rollout workers
  (default 2) running ``--rollout-episodes`` training episodes (default 4, 10 steps each) of
  ``recipes/train/apsnet_cpu.yaml`` on the SAPIEN simulator with the shipped ``cpu`` weights,
  greedy, not recorded; timed from the first submitted episode (worker start-up included), so
  a short measurement reads low. ``--rollout-episodes 0`` skips it (null).
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from garmentfw.spatial import select_action
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import Observation
from garmentfw_apsnet.configuration import APSNetConfig
from garmentfw_apsnet.learner import APSNetLearner
from garmentfw_apsnet.policy import KIND_ORDER, APSNetPolicy

__all__ = ["PlainUNet", "main", "measure"]

GOALS = {"decision_ms_cpu_preset": 500.0}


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


def _median_ms(function: Callable[[], Any], rounds: int) -> tuple[float, Any]:
    times, result = [], None
    for _ in range(rounds):
        start = time.perf_counter()
        result = function()
        times.append(1000.0 * (time.perf_counter() - start))
    return statistics.median(times), result


def _decision(policy: APSNetPolicy, observation: Observation, rounds: int) -> dict[str, Any]:
    """Median ms of a whole decision and of its four parts."""
    policy.act(observation)  # warm-up: mask caches, kernel choice
    total, _ = _median_ms(lambda: policy.act(observation), rounds)
    masks_ms, masks = _median_ms(lambda: policy.masks(observation), rounds)
    inputs_ms, batch = _median_ms(
        lambda: policy.processor.decision_batch(observation, policy.device), rounds)
    with torch.inference_mode():
        network_ms, raw = _median_ms(lambda: policy.network(batch), rounds)
    select_ms, _ = _median_ms(lambda: select_action(
        policy.transforms, observation, policy.combine(raw), masks=masks,
        shoulders_px=policy.shoulders_px(observation)), rounds)
    return {"total": total, "masks": masks_ms, "inputs": inputs_ms, "network": network_ms,
            "select": select_ms, "batch": tuple(batch.shape)}


def _update_ms(rounds: int) -> float:
    """Median ms of one cpu-preset learner step on 32 synthetic stored transitions."""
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
        "kind": rng.choice([KINDS.index(k) for k in KIND_ORDER], b).astype(np.int8),
        "transform_index": rng.integers(0, 80, b).astype(np.int32),
        "pixel": rng.integers(0, size, (b, 2)).astype(np.int32),
        **{f"term.delta_r_{t}": rng.normal(0, 0.05, b).astype(np.float32) for t in "cik"},
    }
    learner = APSNetLearner()
    learner.update(batch)
    ms, _ = _median_ms(lambda: learner.update(batch), rounds)
    return ms


def env_steps_per_h(episodes: int, workers: int, overrides: tuple[str, ...] = ()) -> float:
    """Environment steps per hour of ``workers`` rollout workers over ``episodes`` episodes.

    ``overrides`` change the training recipe (e.g. ``sim=fake`` for a quick check).
    """
    from omegaconf import OmegaConf

    from garmentfw.config import build
    from garmentfw.config.recipes import compose_recipe
    from garmentfw.core import seeded_rng
    from garmentfw.learning.rollouts import Job, LocalRollouts, RayRollouts
    from garmentfw.registry import ComponentKind

    cfg = compose_recipe("config", ["+train=apsnet_cpu", "recorder=none", "policy.checkpoint=cpu",
                                    f"num_workers={workers}", *overrides])
    resolved = {str(k): v for k, v in dict(OmegaConf.to_container(cfg, resolve=True)).items()}  # type: ignore[arg-type]
    resolved["policy"] = {**resolved["policy"], "explore": True}
    sampler = build(ComponentKind.TASK_SAMPLER, cfg.task)
    weights = APSNetPolicy(APSNetConfig(preset="cpu", checkpoint="cpu")).network.state_dict()
    with tempfile.TemporaryDirectory(prefix="garmentfw-bench-") as folder:
        rollouts = (RayRollouts(resolved, Path(folder), 0.0, workers) if workers > 1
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


def measure(*, rounds: int = 5, paper: bool = True, rollout_episodes: int = 4,
            rollout_workers: int = 2) -> dict[str, Any]:
    """The benchmark's fields (see the module docstring)."""
    observation = garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))
    policy = APSNetPolicy(APSNetConfig(preset="cpu"))
    cpu = _decision(policy, observation, rounds)
    batch = policy.processor.decision_batch(observation, policy.device)[:, :4]
    baseline = PlainUNet().eval().to(memory_format=torch.channels_last)  # type: ignore[call-overload]
    with torch.inference_mode():
        baseline(batch)
        baseline_ms, _ = _median_ms(lambda: baseline(batch), max(1, rounds // 2))
    result: dict[str, Any] = {
        "decision_ms_cpu_preset": cpu["total"],
        "breakdown_ms": {k: round(cpu[k], 2) for k in ("masks", "inputs", "network", "select")},
        "baseline_unet_ms": baseline_ms,
        "network_ratio": baseline_ms / cpu["network"],
        "decision_ms_paper_preset": None,
        "paper_device": None,
        "update_ms": _update_ms(rounds),
        "env_steps_per_h": (env_steps_per_h(rollout_episodes, rollout_workers)
                            if rollout_episodes else None),
        "rollout_workers": rollout_workers if rollout_episodes else None,
        "threads": torch.get_num_threads(),
    }
    if paper:
        paper_policy = APSNetPolicy(APSNetConfig(preset="paper"))
        paper_policy.act(observation)
        result["decision_ms_paper_preset"], _ = _median_ms(lambda: paper_policy.act(observation), 1)
        result["paper_device"] = str(paper_policy.device)
    return result


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (``garmentfw bench policy``)."""
    parser = argparse.ArgumentParser(prog="garmentfw bench policy", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--rounds", type=int, default=5, help="timed repetitions (median)")
    parser.add_argument("--no-paper", action="store_true", help="skip the paper-size preset")
    parser.add_argument("--rollout-episodes", type=int, default=4,
                        help="episodes timed for env_steps_per_h (0 skips it)")
    parser.add_argument("--rollout-workers", type=int, default=2, help="rollout workers for it")
    args = parser.parse_args(argv)
    result = measure(rounds=max(1, args.rounds), paper=not args.no_paper,
                     rollout_episodes=max(0, args.rollout_episodes),
                     rollout_workers=max(1, args.rollout_workers))
    if args.json:
        print(json.dumps(result))
        return 0
    for key, value in result.items():
        goal = GOALS.get(key)
        text = f"{value:.1f}" if isinstance(value, float) else str(value)
        if goal is not None and isinstance(value, float):
            text += f"   goal <= {goal:g} ({'meets' if value <= goal else 'misses'}; {value / goal:.2f}x)"
        print(f"{key:26s}{text}")
    return 0
