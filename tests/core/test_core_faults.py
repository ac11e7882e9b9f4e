"""Faults a long run meets: a worker killed during an evaluation, a run whose process is gone."""

import contextlib
import errno
import json
import os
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


def test_a_run_whose_process_is_gone_reads_interrupted_with_its_last_complete_episode(tmp_path,
                                                                                       capsys):
    import signal
    import subprocess

    run_dir = tmp_path / "run"
    assert main(["run", *FAKE, "recorder=mcap", f"hydra.run.dir={run_dir}"]) == 0
    episodes = sorted((run_dir / "episodes").glob("*.mcap"))
    assert len(episodes) == 5
    cut = episodes[-1].read_bytes()
    episodes[-1].write_bytes(cut[: len(cut) // 2])  # the episode in flight when it was killed
    child = subprocess.Popen([sys.executable, "-c", (
        "import json, sys, time; from pathlib import Path; "
        "from garmentfw.rollout.rundir import write_status; "
        "write_status(Path(sys.argv[1]), {'seed': 0}, 'running'); print('ok', flush=True); "
        "time.sleep(120)"), str(run_dir)], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None and child.stdout.readline().strip() == "ok"
        capsys.readouterr()
        assert main(["inspect", str(run_dir)]) == 0
        alive = capsys.readouterr().out.splitlines()
        assert alive[0] == f"{run_dir}: running (process {child.pid} on {os.uname().nodename})"
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait(timeout=30)
    assert json.loads((run_dir / "run.json").read_text())["status"] == "running"
    assert main(["inspect", str(run_dir)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == (f"{run_dir}: interrupted (its process {child.pid} on "
                        f"{os.uname().nodename} is gone)")
    assert lines[1] == "run.json says: running"
    assert lines[2] == f"complete episodes: 4, the last {episodes[-2].name}"


class _Budget:
    """A file whose writes fail with ENOSPC once the files of its disk hold ``left[0]`` bytes."""

    def __init__(self, stream, left):
        self._stream, self._left = stream, left

    def write(self, data):
        if len(data) > self._left[0]:
            raise OSError(errno.ENOSPC, "No space left on device")
        self._left[0] -= len(data)
        return self._stream.write(data)

    def __getattr__(self, name):
        return getattr(self._stream, name)


@contextlib.contextmanager
def _small_disk(tmp_path, monkeypatch, size_bytes):
    """A folder on a filesystem of ``size_bytes`` (a tmpfs where this may mount one, else the
    episode files' writes fail once they hold that much in all)."""
    import subprocess

    mount = tmp_path / "small"
    mount.mkdir()
    made = os.environ.get("GARMENTFW_TEST_NO_MOUNT") is None and subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size_bytes}", "tmpfs", str(mount)],
                          capture_output=True).returncode == 0
    if not made:
        import garmentfw.record.sink as sink

        left = [size_bytes]
        monkeypatch.setattr(sink, "open", lambda path, mode: _Budget(open(path, mode), left),  # noqa: SIM115
                            raising=False)
    try:
        yield mount
    finally:
        if made:
            subprocess.run(["umount", "-l", str(mount)], check=True)  # lazy: hydra keeps run.log open


def test_a_full_disk_while_recording_is_one_line_and_keeps_the_episodes_before(tmp_path, capsys,
                                                                                monkeypatch):
    from garmentfw.record import read_episode

    with _small_disk(tmp_path, monkeypatch, 200 * 1024) as disk:
        run_dir = disk / "run"
        code = main(["run", *FAKE, "recorder=mcap", f"hydra.run.dir={run_dir}"])
        err = capsys.readouterr().err.strip().splitlines()
        assert code == 2 and len(err) == 1, err
        episodes = sorted((run_dir / "episodes").glob("*.mcap"))
        assert 2 <= len(episodes) < 5 and all(p.stat().st_size for p in episodes)
        assert err[0].startswith(f"garmentfw: error: cannot write {run_dir / 'episodes'}")
        assert "MiB free there; an episode takes about 0.06 MiB" in err[0]
        for path in episodes[:-1]:  # all but the one being written when the disk filled
            assert len(read_episode(path).steps) == 2  # whole and readable
        run = json.loads((run_dir / "run.json").read_text())
        assert run["status"] == "failed" and run["error"] == err[0].removeprefix("garmentfw: error: ")
        assert not (run_dir / "run.json.tmp").exists() and not (run_dir / "metrics.json").exists()


def test_sigterm_during_an_evaluation_marks_the_run_interrupted_and_keeps_its_episodes(tmp_path):
    import signal
    import subprocess
    import time

    from garmentfw.record import read_episode

    run_dir = tmp_path / "run"
    args = [a for a in FAKE if not a.startswith(("task.count", "max_steps"))]
    child = subprocess.Popen(
        [sys.executable, "-c", "import sys; from garmentfw.cli.main import main; "
         "sys.exit(main(sys.argv[1:]))", "run", *args, "task.count=400", "max_steps=3",
         "recorder=mcap", f"hydra.run.dir={run_dir}"], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while len(list((run_dir / "episodes").glob("*.mcap"))) < 3:
        assert child.poll() is None and time.monotonic() < deadline
        time.sleep(0.05)
    child.send_signal(signal.SIGTERM)
    _, err = child.communicate(timeout=60)
    assert child.returncode == 143 and err.strip().splitlines()[-1] == "garmentfw: interrupted (SIGTERM)"
    run = json.loads((run_dir / "run.json").read_text())
    assert run["status"] == "interrupted" and run["error"] == "interrupted (SIGTERM)"
    episodes = sorted((run_dir / "episodes").glob("*.mcap"))
    for path in episodes[:-1]:  # the last may be the one in flight
        assert len(read_episode(path).steps) == 3
    assert not (run_dir / "metrics.json").exists()
