"""``garmentfw train`` with APS-Net on the fake simulator: a short run, its log, an exact resume."""

from __future__ import annotations

import json

import numpy as np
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
    result, rows = _train(tmp_path, "run", "train.env_steps=96", "train.tensorboard=true",
                          "train.holdout_every_updates=20")
    assert result["progress"]["env_steps"] >= 96 and result["progress"]["updates"] >= 40
    assert len(rows) == result["progress"]["episodes"]
    assert rows[-1]["epsilon"] < rows[0]["epsilon"] <= 1.0
    held = rows[-1]["holdout_size"]
    assert 1 <= held <= 0.25 * result["progress"]["env_steps"]  # a tenth, by hash
    assert rows[-1]["buffer_size"] + held == result["progress"]["env_steps"]
    for head in ("coverage", "iou", "keypoint", "value"):  # checked against the mean predictor
        assert rows[-1][f"holdout_mse_{head}"] >= 0.0 and rows[-1][f"holdout_mean_mse_{head}"] >= 0.0
        assert rows[-1][f"holdout_ratio_{head}"] == pytest.approx(
            rows[-1][f"holdout_mse_{head}"] / rows[-1][f"holdout_mean_mse_{head}"])
    spread = [row for row in rows if "map_spread_value" in row]  # episodes with greedy steps
    assert spread and all(row[f"map_spread_{m}"] >= 0.0 for row in spread
                          for m in ("coverage", "iou", "keypoint", "value"))
    assert 1 <= rows[-1]["holdout_count"] <= held  # as many as were held out at the last check
    for head in ("coverage", "iou", "keypoint"):  # the maps' factors once 32 are held out
        assert all(0.0 <= row[f"head_scale_slope_{head}"] <= 1.0 for row in rows
                   if f"head_scale_slope_{head}" in row)
    losses = [row["loss"] for row in rows if "loss" in row]
    assert losses and all(loss >= 0.0 for loss in losses)
    final = load_checkpoint(tmp_path / "run" / "checkpoints" / "final", load_buffer=False)
    assert final.buffer is None and final.config["env_steps"] == result["progress"]["env_steps"]
    latest = load_checkpoint(tmp_path / "run" / "checkpoints" / "latest")
    assert latest.buffer is not None and len(latest.buffer) == rows[-1]["buffer_size"]
    assert latest.holdout is not None and len(latest.holdout) == held
    assert json.loads((tmp_path / "run" / "run.json").read_text())["status"] == "finished"
    assert list((tmp_path / "run" / "tensorboard").glob("events.out.tfevents.*"))
    _check_heads_of_the_saved_run(tmp_path / "run", held)


def _check_heads_of_the_saved_run(run, held):
    """``garmentfw inspect RUN --heads``: every held-out transition of the latest checkpoint."""
    from garmentfw.cli.main import main
    from garmentfw.learning.headcheck import run_head_checks

    path, steps, checks = run_head_checks(run, resamples=200)
    assert path == run / "checkpoints" / "latest" and steps >= 96
    assert [c.check.head for c in checks] == ["coverage", "iou", "keypoint", "value"]
    for c in checks:
        assert c.check.count == held and c.check.ratio == pytest.approx(c.check.mse / c.check.mean_mse)
        assert c.ratio.mean == pytest.approx(c.check.ratio) and c.ratio.n == held
        assert 0.0 <= c.ratio.low <= c.ratio.high and c.ratio.level == 0.95
    assert main(["inspect", str(run), "--heads"]) == 0
    assert main(["inspect", str(run / "checkpoints" / "final"), "--heads"]) == 2  # no buffers there


def test_a_resumed_run_continues_exactly(tmp_path):
    _, straight = _train(tmp_path, "straight", "train.env_steps=48")
    _, first = _train(tmp_path, "first", "train.env_steps=23")
    _, second = _train(tmp_path, "second", "train.env_steps=48",
                       f"train.resume_from={tmp_path / 'first'}")
    def same(rows):
        return [{k: v for k, v in row.items()
                 if k not in ("wall_s", "steps_per_s", "worker", "episode_wall_s")
                 and not k.startswith("time.")} for row in rows]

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


def test_a_two_worker_ray_run_spreads_its_episodes_over_both_workers(tmp_path):
    result, rows = _train(tmp_path, "ray", "train.env_steps=48", "num_workers=2")
    assert result["progress"]["env_steps"] >= 48 and result["progress"]["updates"] > 0
    assert len(rows) == result["progress"]["episodes"] >= 16
    workers = {row["worker"] for row in rows}
    assert len(workers) == 2, workers
    assert all(sum(row["worker"] == w for row in rows) >= 4 for w in workers)
    assert sorted(row["episode"] for row in rows) == list(range(len(rows)))
    run = json.loads((tmp_path / "ray" / "run.json").read_text())
    assert run["num_workers"] == 2 and run["status"] == "finished"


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


def test_training_on_recorded_runs_alone_and_then_online(tmp_path):
    from garmentfw.rollout.runner import run_recipe

    recorded = tmp_path / "scripted"
    run_recipe(compose_recipe("config", ["sim=fake", "task=fake", "policy=scripted", "episodes=3",
                                         "max_steps=3", "num_workers=1", "snapshots=false"]),
               recorded)
    result, rows = _train(tmp_path, "offline", "train.env_steps=0", f"train.data=[{recorded}]",
                          "train.offline_updates=12")
    assert result["progress"] == {"env_steps": 0, "updates": 12, "episodes": 0, "since_push": 12,
                                  "offline_updates": 12}
    (row,) = rows
    assert row["phase"] == "offline" and row["offline_episodes"] == 3
    assert row["offline_transitions"] == row["buffer_size"] + row["holdout_size"] >= 3
    assert row["offline_encoded"] == row["offline_transitions"]  # scripted acts off the grid
    assert row["loss"] >= 0.0
    both, rows = _train(tmp_path, "both", "train.env_steps=24", f"train.data=[{recorded}]",
                        "train.offline_updates=4", "train.updates_per_step=0.5")
    assert both["progress"]["updates"] == 4 + 12  # the online updates are not delayed
    assert (rows[-1]["buffer_size"] + rows[-1]["holdout_size"]
            == rows[0]["buffer_size"] + rows[0]["holdout_size"] + 24)


def test_training_on_an_exported_lerobot_dataset_matches_its_mcap(tmp_path, monkeypatch):
    from garmentfw.export import export_lerobot
    from garmentfw.learning import load_offline
    from garmentfw.rollout.runner import run_recipe
    from garmentfw.spatial import transform_set

    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    recorded = tmp_path / "random"
    run_recipe(compose_recipe("config", ["sim=fake", "task=fake", "policy=random", "episodes=2",
                                         "max_steps=3", "num_workers=1", "snapshots=false"]),
               recorded)
    export_lerobot(recorded, tmp_path / "lerobot", "me/random")
    dataset = tmp_path / "lerobot" / "me" / "random"
    mcap = load_offline([recorded], transform_set("apsnet")).transitions
    lerobot = load_offline([dataset], transform_set("apsnet")).transitions
    assert len(lerobot) == len(mcap) >= 2
    for a, b in zip(mcap, lerobot, strict=True):
        assert (a.kind, a.transform_index, a.pixel) == (b.kind, b.transform_index, b.pixel)
        assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.mask, b.mask)
    result, rows = _train(tmp_path, "offline", "train.env_steps=0",
                          f"train.data=[{recorded},{dataset}]", "train.offline_updates=3")
    assert rows[0]["offline_transitions"] == 2 * len(mcap) and result["progress"]["updates"] == 3


def test_training_data_that_is_not_a_recording_is_refused(tmp_path):
    from garmentfw.errors import ConfigError

    (tmp_path / "empty").mkdir()
    with pytest.raises(ConfigError, match=r"train\.data"):
        _train(tmp_path, "run", "train.env_steps=0", f"train.data=[{tmp_path / 'empty'}]")
