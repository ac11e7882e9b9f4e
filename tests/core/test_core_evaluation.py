"""The evaluation protocol: ordered task sets, directions, intervals, curves, workers."""

import json

import numpy as np
import pytest

from garmentfw.cli.main import main
from garmentfw.metrics.stats import mean_interval, ratio_interval
from garmentfw.rollout.episode import EpisodeResult, Success
from garmentfw.rollout.summary import summarize
from garmentfw.types import Direction, EpisodeMeta, GarmentCategory, GarmentSpec, TaskSpec

FAKE = ["sim=fake", "task=fake", "policy=random", "metrics=[unfold]", "recorder=none",
        "snapshots=false", "reward=none"]


def _run(tmp_path, *overrides):
    out = tmp_path / "run"
    try:
        code = main(["run", *FAKE, f"hydra.run.dir={out}", *overrides])
    except SystemExit as stop:
        code = stop.code
    return code, out


def _result(initial, steps, terminated=False):
    task = TaskSpec(task_id="t", seed=0, garment=GarmentSpec(category=GarmentCategory.TOWEL,
                                                             shape_id="s"))
    return EpisodeResult(meta=EpisodeMeta(episode_id="e", task=task, seed=0),
                         initial_metrics=initial, step_metrics=tuple(steps),
                         rewards=(0.0,) * len(steps), primitives=("fling",) * len(steps),
                         wall_time_s=0.0, terminated=terminated)


def test_an_ordered_task_set_runs_every_task_once_in_order(tmp_path):
    code, out = _run(tmp_path, "task.count=6", "episodes=null", "max_steps=1")
    assert code == 0
    summary = json.loads((out / "metrics.json").read_text())
    assert summary["task_ids"] == [f"fake/{i:04d}" for i in range(6)]
    run = json.loads((out / "run.json").read_text())
    assert run["task_ids"] == summary["task_ids"] and run["status"] == "finished"
    code, out = _run(tmp_path, "task.count=6", "episodes=4", "max_steps=1")
    assert json.loads((out / "metrics.json").read_text())["task_ids"] == summary["task_ids"][:4]


def test_more_episodes_than_the_set_holds_is_one_line_and_exit_2(tmp_path, capsys):
    code, out = _run(tmp_path, "task.count=6", "episodes=7")
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "episodes = 7 exceeds the task set's 6 tasks" in err[0]
    assert not (out / "metrics.json").exists()
    assert json.loads((out / "run.json").read_text())["status"] == "failed"


def test_best_of_episode_follows_each_metrics_direction():
    r = _result({"coverage": 0.2, "kd": 0.5},
                [{"coverage": 0.6, "kd": 0.3}, {"coverage": 0.5, "kd": 0.4}])
    summary = summarize([r], {"coverage": Direction.HIGHER, "kd": Direction.LOWER})
    best = summary["episodes"][0]["best_of_episode"]
    assert best == {"coverage": 0.6, "kd": 0.3}
    assert summary["final"]["kd"]["mean"] == 0.4 and summary["directions"]["kd"] == "lower"


def test_bootstrap_interval_is_seeded_and_about_the_normal_width():
    values = np.random.default_rng(3).normal(0.0, 1.0, 50)
    a, b = mean_interval(values, seed=1), mean_interval(values, seed=1)
    assert a == b and a.low < a.mean < a.high
    half = 0.5 * (a.high - a.low)
    assert 0.8 < half / (1.96 * values.std() / np.sqrt(50)) < 1.2
    assert mean_interval([0.7]).low == 0.7 == mean_interval([0.7]).high


def test_a_ratio_of_paired_means_has_a_seeded_interval_about_it_and_bad_pairs_are_refused():
    rng = np.random.default_rng(4)
    baseline = rng.exponential(1.0, 400)
    errors = 0.5 * baseline * rng.uniform(0.5, 1.5, 400)  # about half the baseline, paired
    a, b = ratio_interval(errors, baseline, seed=2), ratio_interval(errors, baseline, seed=2)
    assert a == b and a.mean == pytest.approx(errors.mean() / baseline.mean())
    assert a.low < a.mean < a.high and a.low > 0.4 and a.high < 0.6 and a.n == 400
    with pytest.raises(ValueError, match="paired"):
        ratio_interval([1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match="denominator"):
        ratio_interval([1.0], [0.0])


def test_curves_carry_an_early_finish_forward_and_record_the_09_step():
    early = _result({"coverage": 0.3}, [{"coverage": 0.95}], terminated=True)
    late = _result({"coverage": 0.3}, [{"coverage": 0.5}, {"coverage": 0.7}, {"coverage": 0.92}])
    summary = summarize([early, late], {"coverage": Direction.HIGHER})
    curve = [row["mean"] for row in summary["per_step"]["coverage"]]
    assert curve == pytest.approx([0.3, 0.725, 0.825, 0.935])
    assert [e["coverage_0.9_step"] for e in summary["episodes"]] == [1, 3]
    assert [e["terminated"] for e in summary["episodes"]] == [True, False]
    assert [e["truncated"] for e in summary["episodes"]] == [False, True]
    assert summary["coverage_0.9"] == {"share": 1.0, "mean_step": 2.0, "n": 2}


def test_success_terminates_and_the_step_limit_truncates(tmp_path):
    code, out = _run(tmp_path, "task.count=2", "max_steps=3",
                     "success.metric=coverage", "success.threshold=0.0")
    assert code == 0
    episodes = json.loads((out / "metrics.json").read_text())["episodes"]
    assert all(e["steps"] == 1 and e["terminated"] for e in episodes)
    code, out = _run(tmp_path, "task.count=2", "max_steps=3", "success.metric=")
    episodes = json.loads((out / "metrics.json").read_text())["episodes"]
    assert all(e["steps"] == 3 and e["truncated"] and not e["terminated"] for e in episodes)
    assert Success("kd", 0.1, Direction.LOWER)({"kd": 0.05})
    assert not Success("kd", 0.1, Direction.LOWER)({"kd": 0.2})


def test_success_on_an_unmeasured_metric_is_one_line(tmp_path, capsys):
    code, _ = _run(tmp_path, "success.metric=funnel_score")
    assert code == 2
    assert "success.metric = 'funnel_score' is not measured" in capsys.readouterr().err


def _numbers(out):
    summary = json.loads((out / "metrics.json").read_text())
    for e in summary["episodes"]:
        e.pop("wall_time_s")
    return summary


def test_three_workers_give_the_sequential_numbers(tmp_path):
    code, out = _run(tmp_path, "task.count=5", "episodes=null", "max_steps=2")
    assert code == 0
    sequential = _numbers(out)
    code, out = _run(tmp_path, "task.count=5", "episodes=null", "max_steps=2", "num_workers=3")
    assert code == 0
    assert _numbers(out) == sequential
    assert json.loads((out / "run.json").read_text())["num_workers"] == 3


def test_a_corrupt_stored_set_is_one_line_and_exit_2(tmp_path, capsys):
    from garmentfw.tasks.store import dataset_dir, set_name, sha256

    good = (dataset_dir() / set_name("towel")).read_bytes()
    path = tmp_path / set_name("towel")
    path.write_bytes(good[: len(good) // 2])
    (tmp_path / "checksums.json").write_text(json.dumps({path.name: sha256(path)}))
    code, out = _run(tmp_path, "task=stored", f"task.path={path}")
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is corrupt" in err[0], err
    assert not (out / "metrics.json").exists()


def test_none_components_are_built_through_the_registry(tmp_path):
    from garmentfw.core import RunSink
    from garmentfw.export.sink import LeRobotSink
    from garmentfw.record.null import NullSink
    from garmentfw.rewards import NoReward
    from garmentfw.rollout.runner import EpisodeRunner

    cfg = {"seed": 0, "max_steps": 1, "dense": False, "snapshots": False, "metrics": ["coverage"],
           "success": {"metric": "", "threshold": 0.0}, "sim": {"name": "fake"},
           "policy": {"name": "random"}, "primitives": {}, "reward": None,
           "recorder": {"name": "none"}}
    runner = EpisodeRunner(cfg, tmp_path)
    assert isinstance(runner.reward, NoReward) and isinstance(runner.recorder, NullSink)
    assert not isinstance(runner.recorder, RunSink) and issubclass(LeRobotSink, RunSink)


def test_workers_refuse_a_run_level_recorder(tmp_path, capsys):
    code, _ = _run(tmp_path, "task.count=2", "num_workers=2", "recorder=lerobot")
    assert code == 2
    assert "recorder=lerobot writes one output for the whole run" in capsys.readouterr().err
