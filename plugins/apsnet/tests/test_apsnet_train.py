"""``garmentfw train`` with APS-Net on the fake simulator: a short run, its log, an exact resume."""

from __future__ import annotations

import json

import pytest
import torch

from garmentfw.config.recipes import compose_recipe
from garmentfw.learning import load_checkpoint
from garmentfw.learning.train import train

SHORT = ["+train=apsnet_cpu", "sim=fake", "task=fake", "recorder=none", "max_steps=3",
         "num_workers=1", "train.batch_size=8", "train.warmup_steps=8",
         "train.checkpoint_every_episodes=8", "train.tensorboard=false"]


def _train(tmp_path, name, *overrides):
    cfg = compose_recipe("config", [*SHORT, *overrides])
    result = train(cfg, tmp_path / name)
    rows = [json.loads(line) for line in (tmp_path / name / "train_log.jsonl").read_text().splitlines()]
    return result, rows


def test_a_short_run_learns_and_writes_its_checkpoints(tmp_path):
    result, rows = _train(tmp_path, "run", "train.env_steps=96", "train.tensorboard=true")
    assert result["progress"]["env_steps"] >= 96 and result["progress"]["updates"] >= 40
    assert len(rows) == result["progress"]["episodes"]
    assert rows[-1]["epsilon"] < rows[0]["epsilon"] <= 1.0
    assert rows[-1]["buffer_size"] == result["progress"]["env_steps"]
    losses = [row["loss"] for row in rows if "loss" in row]
    assert losses and all(loss >= 0.0 for loss in losses)
    final = load_checkpoint(tmp_path / "run" / "checkpoints" / "final", load_buffer=False)
    assert final.buffer is None and final.config["env_steps"] == result["progress"]["env_steps"]
    latest = load_checkpoint(tmp_path / "run" / "checkpoints" / "latest")
    assert latest.buffer is not None and len(latest.buffer) == rows[-1]["buffer_size"]
    assert json.loads((tmp_path / "run" / "run.json").read_text())["status"] == "finished"
    assert list((tmp_path / "run" / "tensorboard").glob("events.out.tfevents.*"))


def test_a_resumed_run_continues_exactly(tmp_path):
    _, straight = _train(tmp_path, "straight", "train.env_steps=48")
    _, first = _train(tmp_path, "first", "train.env_steps=23")
    _, second = _train(tmp_path, "second", "train.env_steps=48",
                       f"train.resume_from={tmp_path / 'first'}")
    def same(rows):
        return [{k: v for k, v in row.items() if k not in ("wall_s", "steps_per_s")} for row in rows]

    assert 6 <= len(first) < len(straight)
    assert same(first + second) == same(straight)  # the same episodes, actions, losses
    a = load_checkpoint(tmp_path / "straight" / "checkpoints" / "final", load_buffer=False)
    b = load_checkpoint(tmp_path / "second" / "checkpoints" / "final", load_buffer=False)
    for name, tensor in a.learner.weights.items():
        assert torch.equal(tensor, b.learner.weights[name]), name


def test_training_refuses_a_policy_without_a_learner(tmp_path):
    from garmentfw.errors import ConfigError

    cfg = compose_recipe("config", ["sim=fake", "task=fake", "policy=random", "recorder=none",
                                    "train.env_steps=6"])
    with pytest.raises(ConfigError, match="no learner for policy 'random'"):
        train(cfg, tmp_path / "random")
    assert json.loads((tmp_path / "random" / "run.json").read_text())["status"] == "failed"


class _DiesOnce:
    """A rollout worker that kills its process in its first episode (while ``marker`` is absent)."""

    marker = ""

    def __init__(self, resolved, run_dir, record_share):
        from garmentfw.learning.rollouts import RolloutWorker

        self.inner = RolloutWorker(resolved, run_dir, record_share)

    def run(self, job, weights):
        import os
        from pathlib import Path

        if not Path(self.marker).exists():
            Path(self.marker).touch()
            os._exit(1)
        return self.inner.run(job, weights)

    def close(self):
        self.inner.close()


def test_a_dead_ray_worker_is_replaced_and_its_episode_rerun(tmp_path):
    import numpy as np
    from omegaconf import OmegaConf

    from garmentfw.learning.rollouts import Job, RayRollouts
    from garmentfw.testing import FakeTaskSampler

    cfg = compose_recipe("config", [*SHORT, "num_workers=2"])
    resolved = OmegaConf.to_container(cfg, resolve=True)
    resolved["policy"]["explore"] = True
    worker = type("DiesOnce", (_DiesOnce,), {"marker": str(tmp_path / "died")})
    rollouts = RayRollouts(resolved, tmp_path, 1.0, 2, worker=worker)
    try:
        task = FakeTaskSampler().sample(np.random.default_rng(0))
        rollouts.submit(Job(index=0, task=task, seed=0, env_steps=0), None)
        outcome = rollouts.next()
    finally:
        rollouts.close()
    assert (tmp_path / "died").exists()
    assert outcome.restarts == 1 and len(outcome.transitions) == 3
