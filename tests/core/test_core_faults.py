"""Faults a long run meets: a worker killed during an evaluation."""

import json
import sys

from omegaconf import OmegaConf

from garmentfw.cli.main import main
from garmentfw.config.recipes import compose_recipe

FAKE = ["sim=fake", "task=fake", "policy=random", "metrics=[unfold]", "recorder=none",
        "snapshots=false", "reward=none", "task.count=5", "episodes=null", "max_steps=2"]


class _DiesOnce:
    """An evaluation worker that kills its own process (SIGKILL) in episode ``index`` once."""

    marker = ""
    index = 0

    def __init__(self, resolved, run_dir):
        from garmentfw.rollout.workers import EvalWorker

        self.inner = EvalWorker(resolved, run_dir)

    def directions(self):
        return self.inner.directions()

    def run(self, index, task, seed):
        import os
        import signal
        from pathlib import Path

        if index == self.index and not Path(self.marker).exists():
            Path(self.marker).write_text(str(os.getpid()))
            os.kill(os.getpid(), signal.SIGKILL)
        return self.inner.run(index, task, seed)

    def close(self):
        self.inner.close()


def _by_value():
    """Ray's workers cannot import this test module: send its worker classes by value."""
    from ray import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])


def _numbers(summary):
    for episode in summary["episodes"]:
        episode.pop("wall_time_s")
    return summary


def test_a_worker_killed_during_an_evaluation_is_replaced_and_its_episode_rerun(tmp_path):
    from garmentfw.rollout.runner import plan_tasks
    from garmentfw.rollout.summary import summarize
    from garmentfw.rollout.workers import run_on_workers
    from garmentfw.testing.fake_sim import FakeTaskSampler, FakeTaskSamplerConfig

    assert main(["run", *FAKE, f"hydra.run.dir={tmp_path / 'alone'}"]) == 0
    undisturbed = _numbers(json.loads((tmp_path / "alone" / "metrics.json").read_text()))

    _by_value()
    cfg = compose_recipe("config", [*FAKE, "num_workers=2"])
    resolved = OmegaConf.to_container(cfg, resolve=True)
    tasks = plan_tasks(FakeTaskSampler(FakeTaskSamplerConfig(count=5)), 0, None)
    worker = type("DiesOnce", (_DiesOnce,), {"marker": str(tmp_path / "died"), "index": 2})
    results, directions = run_on_workers(resolved, tmp_path / "killed", tasks, 0, 2, worker=worker)
    assert (tmp_path / "died").exists()
    assert [r.meta.task.task_id for r in results] == [t.task_id for t in tasks]
    assert _numbers(summarize(results, directions, seed=0)) == undisturbed


def test_a_worker_that_dies_on_every_try_ends_the_run_in_one_line(tmp_path):
    import pytest

    from garmentfw.errors import GarmentfwError
    from garmentfw.rollout.runner import plan_tasks
    from garmentfw.rollout.workers import run_on_workers
    from garmentfw.testing.fake_sim import FakeTaskSampler, FakeTaskSamplerConfig

    class _AlwaysDies(_DiesOnce):
        def run(self, index, task, seed):
            import os
            import signal

            os.kill(os.getpid(), signal.SIGKILL)

    _by_value()
    cfg = compose_recipe("config", [*FAKE, "num_workers=2"])
    resolved = OmegaConf.to_container(cfg, resolve=True)
    tasks = plan_tasks(FakeTaskSampler(FakeTaskSamplerConfig(count=1)), 0, None)
    with pytest.raises(GarmentfwError) as error:
        run_on_workers(resolved, tmp_path / "run", tasks, 0, 2, worker=_AlwaysDies)
    message = str(error.value)
    assert "\n" not in message and "killed its worker 4 times" in message
    assert "num_workers=1" in message
