"""The profile of a training step, read from a real training run's log on the fake simulator."""

from __future__ import annotations

import json

import pytest

from garmentfw.bench.profile import DRIVER_PARTS, WORKER_PARTS, format_profile, profile, training_run
from garmentfw.learning.train import learner_threads
from garmentfw.testing.training import FAKE_TRAINING


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    folder = tmp_path_factory.mktemp("profile") / "run"
    overrides = [o for o in FAKE_TRAINING if not o.startswith("num_workers")]
    return training_run("apsnet", 18, folder, workers=1,
                        overrides=[*overrides, "policy.preset=cpu", "policy.runtime=torch"])


def test_every_episode_row_carries_its_parts(log):
    rows = [json.loads(line) for line in log.read_text().splitlines()]
    assert len(rows) == 6  # 18 steps of 3-step episodes
    for row in rows:
        assert row["time.decision#"] == 3 and row["time.primitive#"] == 3
        assert row["time.decision.network"] > 0 and row["time.reset"] > 0
        worker = sum(row.get(f"time.{part}", 0.0) for part in WORKER_PARTS)
        assert worker <= row["episode_wall_s"] + 1e-6
    assert sum(row.get("time.update#", 0) for row in rows) == rows[-1]["updates"]


def test_the_profile_sums_the_rows_after_the_skipped_steps(log):
    rows = [json.loads(line) for line in log.read_text().splitlines()]
    result = profile(log, skip_steps=6)
    timed = rows[2:]  # the row at step 6 starts the timed span; later rows are in it
    assert result["env_steps"] == rows[-1]["env_steps"] - rows[1]["env_steps"] == 12
    steps = result["env_steps"]
    assert result["parts_s"]["decision"] == pytest.approx(sum(r["time.decision"] for r in timed) / steps)
    assert result["env_steps_per_h"] == pytest.approx(
        steps / (rows[-1]["wall_s"] - rows[1]["wall_s"]) * 3600)
    assert result["self_s"]["decision"] < result["parts_s"]["decision"]
    assert result["calls"]["decision"] == pytest.approx(1.0)  # one decision per step
    table = format_profile(result, "apsnet")
    assert "| decision.network |" in table and "| update.backward |" in table
    assert all(f"| {part} |" in table for part in ("reset", "primitive", "update"))
    assert set(DRIVER_PARTS) >= {"wait", "update"}
    with pytest.raises(ValueError, match="run longer"):
        profile(log, skip_steps=100)


def test_the_learner_gets_the_cores_the_workers_leave(monkeypatch):
    monkeypatch.setattr("os.cpu_count", lambda: 8)
    assert learner_threads(0, 2, "") == 6
    assert learner_threads(0, 8, "") == 1
    assert learner_threads(0, 1, "") == 0  # one worker in this process: torch's default
    assert learner_threads(0, 4, "auto") == 0  # a cluster's workers are elsewhere
    assert learner_threads(3, 2, "") == 3


def test_a_training_run_too_short_to_read_is_refused_before_it_runs():
    from garmentfw.bench.workers import main
    from garmentfw.errors import ConfigError

    with pytest.raises(ConfigError, match=r"--train-steps 50: give 0 .* or at least 120"):
        main(["--train-steps", "50"])
    with pytest.raises(ConfigError, match="--profile reads a training run"):
        main(["--profile", "--train-steps", "0"])
