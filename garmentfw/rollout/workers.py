"""Evaluation on workers: Ray actors, each with its own simulator, running episodes by index.

Each worker builds every component of the recipe itself (:class:`EpisodeRunner`) and runs
the episodes it is handed (:class:`garmentfw.rollout.pool.WorkerPool`, which replaces a worker
that dies and reruns its episode); an episode's task and seed depend only on its index, so the
results equal a sequential run's. Ray starts a local cluster with ``num_workers`` CPUs unless
``address`` names one (``auto``, ``ray://head:10001``); there the workers need this project
installed in the same environment as here.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from tqdm import tqdm

from garmentfw.rollout.episode import EpisodeResult
from garmentfw.rollout.pool import WorkerPool, check_shared_sinks
from garmentfw.types import Direction, TaskSpec

__all__ = ["EvalWorker", "run_on_workers"]


class EvalWorker:
    """One evaluation worker (a Ray actor of :func:`run_on_workers`)."""

    def __init__(self, resolved: Mapping[str, Any], run_dir: str) -> None:
        from garmentfw.rollout.runner import EpisodeRunner

        self.runner = EpisodeRunner(resolved, Path(run_dir))

    def directions(self) -> dict[str, Direction]:
        """The metrics' directions."""
        return dict(self.runner.directions)

    def run(self, index: int, task: TaskSpec, seed: int) -> EpisodeResult:
        """Episode ``index`` on ``task`` of a run seeded ``seed``."""
        return self.runner.run(index, task, seed)

    def close(self) -> None:
        """Close the simulator."""
        self.runner.close()


def run_on_workers(resolved: Mapping[str, Any], run_dir: Path, tasks: list[TaskSpec], seed: int,
                   num_workers: int, *, address: str = "", worker: type = EvalWorker
                   ) -> tuple[list[EpisodeResult], dict[str, Direction]]:
    """Run episode ``i`` on ``tasks[i]`` for every i on ``num_workers`` Ray actors of ``worker``.

    Returns the results in episode order and the metrics' directions. A worker that dies is
    replaced and its episode run again, so every task runs exactly once to its end.

    Raises:
        ConfigError: Ray is missing, or the recorder cannot be shared between workers.
        GarmentfwError: One episode killed its worker more than
            :data:`garmentfw.rollout.pool.MAX_RESTARTS` times.

    """
    check_shared_sinks(resolved)
    pool = WorkerPool(worker, (dict(resolved), str(run_dir)), min(num_workers, len(tasks)),
                      address=address)
    results: dict[int, EpisodeResult] = {}
    try:
        directions: dict[str, Direction] = pool.call("directions")[0] if pool.idle() else {}
        jobs = iter(enumerate(tasks))
        with tqdm(total=len(tasks), desc="episodes", unit="ep", disable=None) as bar:
            for index, task in itertools.islice(jobs, pool.idle()):
                pool.submit(index, index, task, seed)
            while pool.pending():
                finished = pool.next()
                results[finished.key] = finished.result
                bar.update()
                for index, task in itertools.islice(jobs, 1):
                    pool.submit(index, index, task, seed)
    finally:
        pool.close()
    return [results[i] for i in range(len(tasks))], directions
