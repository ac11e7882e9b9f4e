"""Faults of a training run: stopped by SIGTERM or SIGINT, then resumed."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest
import torch

from garmentfw.config.recipes import compose_recipe
from garmentfw.learning import load_checkpoint
from garmentfw.learning.train import train

SHORT = ["sim=fake", "task=fake", "recorder=none", "max_steps=3", "num_workers=1",
         "train.batch_size=8", "train.warmup_steps=8", "train.checkpoint_every_episodes=8",
         "train.tensorboard=false"]
VOLATILE = ("wall_s", "steps_per_s", "worker", "episode_wall_s")


def _rows(run_dir):
    return [{k: v for k, v in json.loads(line).items()
             if k not in VOLATILE and not k.startswith("time.")}
            for line in (run_dir / "train_log.jsonl").read_text().splitlines()]


def _cli(*args):
    return [sys.executable, "-c", "import sys; from garmentfw.cli.main import main; "
            "sys.exit(main(sys.argv[1:]))", "train", *SHORT, *args]


@pytest.mark.parametrize(("stop", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_stopped_run_saves_a_checkpoint_and_resumes_exactly(tmp_path, stop, code):
    straight_dir = tmp_path / "straight"
    train(compose_recipe("config", ["+train=apsnet_cpu", *SHORT, "train.env_steps=48"]),
          straight_dir)
    first = tmp_path / "first"
    child = subprocess.Popen(_cli("train.env_steps=48", f"hydra.run.dir={first}"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    log = first / "train_log.jsonl"
    deadline = time.monotonic() + 300
    while not (log.exists() and len(log.read_text().splitlines()) >= 4):
        assert child.poll() is None and time.monotonic() < deadline, child.communicate()
        time.sleep(0.05)
    os.kill(child.pid, stop)
    _, err = child.communicate(timeout=300)
    assert child.returncode == code, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("garmentfw: interrupted: SIGTERM at " if stop == signal.SIGTERM else "garmentfw: interrupted: SIGINT at ")
    assert f"resume: garmentfw train {' '.join(SHORT)} train.env_steps=48 train.resume_from={first} hydra.run.dir={first}-resumed" in last
    run = json.loads((first / "run.json").read_text())
    assert run["status"] == "interrupted" and run["process"]["pid"] == child.pid
    saved = load_checkpoint(first / "checkpoints" / "latest")
    done = saved.config["progress"]["episodes"]
    assert 4 <= done < 16 and len(_rows(first)) == done  # stopped early, every logged episode saved

    second = tmp_path / "second"
    resumed = subprocess.run(_cli("train.env_steps=48", f"train.resume_from={first}",
                                  f"hydra.run.dir={second}"), capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert _rows(first) + _rows(second) == _rows(straight_dir)
    a = load_checkpoint(straight_dir / "checkpoints" / "final", load_buffer=False)
    b = load_checkpoint(second / "checkpoints" / "final", load_buffer=False)
    for name, tensor in a.learner.weights.items():
        assert torch.equal(tensor, b.learner.weights[name]), name


def test_a_stop_during_the_offline_updates_resumes_them(tmp_path, monkeypatch):
    from garmentfw_apsnet.learner import APSNetLearner

    from garmentfw.errors import Interrupted
    from garmentfw.rollout.runner import run_recipe

    recorded = tmp_path / "scripted"
    run_recipe(compose_recipe("config", ["sim=fake", "task=fake", "policy=scripted", "episodes=3",
                                         "max_steps=3", "num_workers=1", "snapshots=false"]),
               recorded)
    data = ["+train=apsnet_cpu", *SHORT, f"train.data=[{recorded}]", "train.offline_updates=30",
            "train.env_steps=12"]
    straight_dir = tmp_path / "straight"
    train(compose_recipe("config", data), straight_dir)

    update, calls = APSNetLearner.update, []

    def stopped_at_the_twelfth(self, batch):
        calls.append(1)
        if len(calls) == 12:
            os.kill(os.getpid(), signal.SIGTERM)  # the test's scheduler stops the run
        return update(self, batch)

    monkeypatch.setattr(APSNetLearner, "update", stopped_at_the_twelfth)
    first = tmp_path / "first"
    with pytest.raises(Interrupted, match="SIGTERM at 0 env steps") as stopped:
        train(compose_recipe("config", data), first)
    assert stopped.value.exit_code == 143
    monkeypatch.setattr(APSNetLearner, "update", update)
    progress = load_checkpoint(first / "checkpoints" / "latest").config["progress"]
    assert progress["offline_updates"] == 12 and progress["env_steps"] == 0
    assert json.loads((first / "run.json").read_text())["status"] == "interrupted"
    second = tmp_path / "second"
    train(compose_recipe("config", [*data, f"train.resume_from={first}"]), second)
    straight = _rows(straight_dir)
    resumed = _rows(second)
    assert resumed[0]["phase"] == "offline" and resumed[0]["updates"] == 30
    assert resumed[1:] == straight[1:]
    a = load_checkpoint(straight_dir / "checkpoints" / "final", load_buffer=False)
    b = load_checkpoint(second / "checkpoints" / "final", load_buffer=False)
    for name, tensor in a.learner.weights.items():
        assert torch.equal(tensor, b.learner.weights[name]), name


def test_a_resumed_run_keeps_the_original_config_and_data_in_its_checkpoints(tmp_path):
    from garmentfw.report.checkpoints import checkpoints_of, recipe_text
    from garmentfw.rollout.runner import run_recipe

    recorded = tmp_path / "scripted"
    run_recipe(compose_recipe("config", ["sim=fake", "task=fake", "policy=scripted", "episodes=2",
                                         "max_steps=3", "num_workers=1", "snapshots=false"]),
               recorded)
    base = ["+train=apsnet_cpu", *SHORT, "train.offline_updates=5"]
    train(compose_recipe("config", [*base, f"train.data=[{recorded}]", "train.env_steps=9"]),
          tmp_path / "first")
    train(compose_recipe("config", [*base, "train.env_steps=18",
                                    f"train.resume_from={tmp_path / 'first'}"]), tmp_path / "second")
    final = load_checkpoint(tmp_path / "second" / "checkpoints" / "final", load_buffer=False)
    run = final.config["run"]["train"]
    assert run["data"] == [str(recorded)] and run["resume_from"] == "" and run["env_steps"] == 9
    (resume,) = final.config["resumes"]
    assert resume["from"] == str(tmp_path / "first") and resume["run_dir"] == str(tmp_path / "second")
    assert resume["env_steps"] >= 9
    (info,) = checkpoints_of({"policy": {"name": "apsnet", "checkpoint": str(
        tmp_path / "second" / "checkpoints" / "final")}})
    assert f"first 5 updates offline on {recorded}" in recipe_text(info)
    assert f"resumed from {tmp_path / 'first'}" in recipe_text(info)
