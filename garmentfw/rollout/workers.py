"""Rollout workers: Ray actors, each with its own simulator, running episodes by index.

Each worker builds every component of the recipe itself (:class:`EpisodeRunner`) and runs
the episodes it is handed; an episode's task and seed depend only on its index, so the
results equal a sequential run's. Ray starts a local cluster with ``num_workers`` CPUs unless
``address`` names one (``auto``, ``ray://head:10001``); there the workers need this project
installed in the same environment as here.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from tqdm import tqdm

from garmentfw.errors import ConfigError
from garmentfw.rollout.episode import EpisodeResult
from garmentfw.types import Direction, TaskSpec

__all__ = ["check_shared_sinks", "run_on_workers", "start_ray", "thread_env"]


class _Worker:
    """One rollout worker (wrapped as a Ray actor by :func:`run_on_workers`)."""

    def __init__(self, resolved: Mapping[str, Any], run_dir: str) -> None:
        from garmentfw.rollout.runner import EpisodeRunner

        self.runner = EpisodeRunner(resolved, Path(run_dir))

    def directions(self) -> dict[str, Direction]:
        return dict(self.runner.directions)

    def run(self, index: int, task: TaskSpec, seed: int) -> tuple[int, EpisodeResult]:
        return index, self.runner.run(index, task, seed)

    def close(self) -> None:
        self.runner.close()


def check_shared_sinks(resolved: Mapping[str, Any]) -> None:
    """Refuse a run-level recorder (:class:`garmentfw.core.RunSink`): workers cannot share it."""
    from garmentfw.config import component_config
    from garmentfw.core import RunSink
    from garmentfw.registry import ComponentKind

    node = resolved.get("recorder") or {"name": "none"}
    entry, _ = component_config(ComponentKind.SINK, node)
    target = entry.factory.load()  # a class, or a function that builds one
    if isinstance(target, type) and issubclass(target, RunSink):
        raise ConfigError(f"recorder={entry.name} writes one output for the whole run and cannot be "
                          "shared by workers; use num_workers=1, or recorder=mcap and export the "
                          "episodes afterwards (garmentfw export)")


def run_on_workers(resolved: Mapping[str, Any], run_dir: Path, tasks: list[TaskSpec], seed: int,
                   num_workers: int, *, address: str = "") -> tuple[list[EpisodeResult],
                                                                   dict[str, Direction]]:
    """Run episode ``i`` on ``tasks[i]`` for every i on ``num_workers`` Ray actors.

    Returns the results in episode order and the metrics' directions.

    Raises:
        ConfigError: Ray is missing, or the recorder cannot be shared between workers.

    """
    check_shared_sinks(resolved)
    try:
        import ray
    except ModuleNotFoundError:
        raise ConfigError("num_workers > 1 needs Ray: pip install 'ray==2.60.0' (or use "
                          "num_workers=1)") from None
    started_here = start_ray(num_workers, address)
    remote: Any = ray.remote(num_cpus=1)(_Worker)
    count = min(num_workers, len(tasks))
    actors: list[Any] = [remote.remote(dict(resolved), str(run_dir)) for _ in range(count)]
    try:
        directions: dict[str, Direction] = ray.get(actors[0].directions.remote()) if actors else {}
        pool: Any = ray.util.ActorPool(actors)
        jobs = list(enumerate(tasks))
        results: dict[int, EpisodeResult] = {}
        stream = pool.map_unordered(lambda actor, job: actor.run.remote(job[0], job[1], seed), jobs)
        for index, result in tqdm(stream, total=len(tasks), desc="episodes", unit="ep",
                                  disable=None):
            results[index] = result
        ray.get([a.close.remote() for a in actors])
    finally:
        for actor in actors:
            ray.kill(actor)
        if started_here:
            ray.shutdown()
    return [results[i] for i in range(len(tasks))], directions


def start_ray(num_workers: int, address: str = "") -> bool:
    """Connect to the cluster at ``address``, or start a local one with ``num_workers`` CPUs.

    Either way the job's workers run with one compute thread (:func:`thread_env`). Returns
    whether this call started Ray (and so its caller shuts it down). Ray must be importable.
    """
    import ray

    if ray.is_initialized():
        return False
    options: dict[str, Any] = {"log_to_driver": False, "configure_logging": False,
                               "runtime_env": {"env_vars": thread_env()}}
    if address:
        ray.init(address=address, **options)
    else:
        # "local": a new cluster of this job's own, even where `ray start` runs one here
        ray.init(address="local", num_cpus=num_workers, include_dashboard=False, **options)
    return True


def thread_env() -> dict[str, str]:
    """One compute thread per worker (numba, BLAS), as a worker has one CPU."""
    keep = {k: os.environ[k] for k in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS") if k in os.environ}
    return {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", **keep}
