"""Conformance check of a learned policy: ``garmentfw train`` runs, learns and resumes exactly.

Every learner plugin's tests call :func:`check_training` with the overrides that select its
training recipe; the runs use the fake simulator, one local worker and no recording, so they
take seconds. Needs the ``learning`` extra.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from garmentfw.core import Policy, Primitive, Reward
from garmentfw.testing.checks import _Checks, _expect
from garmentfw.timing import SPAN_PREFIX
from garmentfw.types import EpisodeMeta, PrimitiveKind

if TYPE_CHECKING:
    from garmentfw.learning import Batch

__all__ = ["FAKE_TRAINING", "check_training", "fake_transitions"]

FAKE_TRAINING = ("sim=fake", "task=fake", "recorder=none", "max_steps=3", "num_workers=1",
                 "train.batch_size=8", "train.warmup_steps=8", "train.checkpoint_every_episodes=8",
                 "train.tensorboard=false", "train.offline_updates=0")
"""Overrides of a fast training run on the fake simulator."""

_TIMING = ("wall_s", "steps_per_s", "episode_wall_s")
"""Log fields that are wall times (and the ``time.*`` spans): not compared between runs."""


def _train(folder: Path, overrides: Sequence[str]) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    from garmentfw.config.recipes import compose_recipe
    from garmentfw.learning.train import train

    result = train(compose_recipe("config", [*FAKE_TRAINING, *overrides]), folder)
    lines = (folder / "train_log.jsonl").read_text().splitlines()
    rows = [{k: v for k, v in json.loads(line).items()
             if k not in _TIMING and not k.startswith(SPAN_PREFIX)} for line in lines]
    return result, rows


def check_training(overrides: Sequence[str], folder: Path, *, env_steps: int = 48) -> None:
    """Train ``env_steps`` steps straight, and in two runs (the second resumed from the first).

    Checks: the run ends with ``env_steps`` steps, updates and finite non-negative losses in
    its log, a ``final`` checkpoint a policy loads, and the resumed pair logs the same
    episodes, actions and losses as the straight run and ends with the same weights.

    Args:
        overrides: Hydra overrides choosing the training recipe (e.g. ``["train=flingbot_cpu"]``).
        folder: An empty folder for the three run directories.
        env_steps: Steps of the straight run (the first half-run stops at about half).

    """
    import math

    import torch

    from garmentfw.learning import load_checkpoint

    checks = _Checks(f"training with {list(overrides)}")
    straight, rows = _train(folder / "straight", [*overrides, f"train.env_steps={env_steps}"])
    progress = straight["progress"]

    def learns() -> None:
        _expect(progress["env_steps"] >= env_steps and progress["updates"] > 0,
                f"progress {progress} after {env_steps} steps")
        losses = [row["loss"] for row in rows if "loss" in row]
        _expect(bool(losses) and all(math.isfinite(x) and x >= 0.0 for x in losses),
                f"losses {losses} are not finite and non-negative")
        final = folder / "straight" / "checkpoints" / "final"
        _expect(load_checkpoint(final, load_buffer=False).config["env_steps"] == progress["env_steps"],
                "the final checkpoint's env_steps differ from the run's")

    def resumes() -> None:
        _, first = _train(folder / "first", [*overrides, f"train.env_steps={env_steps // 2 - 1}"])
        _, second = _train(folder / "second", [*overrides, f"train.env_steps={env_steps}",
                                               f"train.resume_from={folder / 'first'}"])
        _expect(first + second == rows, "the resumed runs' log differs from the straight run's")
        a = load_checkpoint(folder / "straight" / "checkpoints" / "final", load_buffer=False)
        b = load_checkpoint(folder / "second" / "checkpoints" / "final", load_buffer=False)
        differ = [k for k, v in a.learner.weights.items() if not torch.equal(v, b.learner.weights[k])]
        _expect(not differ, f"resumed weights differ: {differ[:3]}")

    checks.run("learns", learns)
    checks.run("resumes_exactly", resumes)
    checks.done()


def fake_transitions(make_policy: Callable[[], Policy], primitives: Mapping[PrimitiveKind, Primitive],
                     reward: Reward, *, episodes: int = 2, max_steps: int = 3) -> Batch:
    """The steps of ``episodes`` fake-simulator episodes of a policy, as one training batch.

    Episode ``i`` runs the task ``FakeTaskSampler`` draws from seed ``i``, with seed ``i``.
    """
    import numpy as np

    from garmentfw.learning import Transition, stack_transitions
    from garmentfw.metrics import CoverageMetric
    from garmentfw.rollout import run_episode
    from garmentfw.testing.episodes import _Collect
    from garmentfw.testing.fake_sim import FakeSimulator, FakeTaskSampler

    transitions = []
    for episode in range(episodes):
        sink = _Collect(None)
        task = FakeTaskSampler().sample(np.random.default_rng(episode))
        run_episode(sim=FakeSimulator(), policy=make_policy(), primitives=primitives,
                    meta=EpisodeMeta(episode_id=f"fake-{episode}", task=task, seed=episode),
                    metrics=[CoverageMetric()], reward=reward, sink=sink, max_steps=max_steps)
        transitions += [Transition.from_step(step) for step in sink.steps]
    return stack_transitions(transitions)
