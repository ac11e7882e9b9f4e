"""One pool of Ray actors for evaluation and training: one job in flight each, dead ones replaced.

:class:`WorkerPool` hands each job to an idle actor (``actor.run.remote(*args)``) and returns
finished jobs in completion order. An actor that dies (killed, out of memory, a crash in native
code) is replaced by a new one and its job runs again from the start with the same arguments,
up to ``max_restarts`` times per job; the job's result then says how often it was rerun. Since
an episode's task and seed depend only on its index, a rerun episode is the episode an
undisturbed run would have had.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.timing import span

__all__ = ["MAX_RESTARTS", "Finished", "WorkerPool", "check_shared_sinks", "import_ray",
           "start_ray", "thread_env"]

MAX_RESTARTS = 3
"""Times one job may kill its worker and run again before the run stops."""


def import_ray() -> Any:
    """The ``ray`` module.

    Raises:
        ConfigError: Ray is not installed.

    """
    try:
        import ray
    except ModuleNotFoundError:
        raise ConfigError("num_workers > 1 needs Ray: pip install 'ray==2.60.0' (or use "
                          "num_workers=1)") from None
    return ray


def check_shared_sinks(resolved: Mapping[str, Any]) -> None:
    """Refuse a run-level recorder (:class:`garmentfw.core.RunSink`): workers cannot share it."""
    from garmentfw.config import component_config
    from garmentfw.config.checks import NONE
    from garmentfw.core import RunSink
    from garmentfw.registry import ComponentKind

    node = resolved.get("recorder") or {"name": NONE}
    entry, _ = component_config(ComponentKind.SINK, node)
    target = entry.factory.load()  # a class, or a function that builds one
    if isinstance(target, type) and issubclass(target, RunSink):
        raise ConfigError(f"recorder={entry.name} writes one output for the whole run and cannot be "
                          "shared by workers; use num_workers=1, or recorder=mcap and export the "
                          "episodes afterwards (garmentfw export)")


def start_ray(num_workers: int, address: str = "") -> bool:
    """Connect to the cluster at ``address``, or start a local one with ``num_workers`` CPUs.

    Either way the job's workers run with one compute thread (:func:`thread_env`). Returns
    whether this call started Ray (and so its caller shuts it down). Ray must be importable.
    """
    ray = import_ray()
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


@dataclass(frozen=True)
class Finished:
    """A job the pool finished."""

    key: Any
    """What the caller submitted the job as."""
    result: Any
    """The actor's return value."""
    restarts: int
    """Times the job's worker died and the job ran again."""


class WorkerPool:
    """``size`` Ray actors of ``worker(*worker_args)``, one job in flight each.

    Args:
        worker: The actor class; its ``run(*args)`` runs one job.
        worker_args: Arguments of every actor's constructor.
        size: Actors (each takes one CPU of the cluster).
        address: The Ray cluster (empty: a local one with ``size`` CPUs, shut down by
            :meth:`close`).
        max_restarts: Reruns allowed per job after its worker died.

    Raises:
        ConfigError: Ray is not installed.

    """

    def __init__(self, worker: type, worker_args: tuple[Any, ...], size: int, *,
                 address: str = "", max_restarts: int = MAX_RESTARTS) -> None:
        self._ray = import_ray()
        self._started_here = start_ray(size, address)
        remote = self._ray.remote(num_cpus=1, max_restarts=0)(worker)
        self._make: Callable[[], Any] = lambda: remote.remote(*worker_args)
        self._idle: list[Any] = [self._make() for _ in range(size)]
        self._flight: dict[Any, tuple[Any, Any, tuple[Any, ...], int]] = {}
        self.size, self.max_restarts = size, max_restarts

    def idle(self) -> int:
        """Actors without a job."""
        return len(self._idle)

    def pending(self) -> int:
        """Jobs in flight."""
        return len(self._flight)

    def call(self, method: str, *args: Any) -> list[Any]:
        """``method(*args)`` on every idle actor, waited for (e.g. to read what they built)."""
        return list(self._ray.get([getattr(a, method).remote(*args) for a in self._idle]))

    def submit(self, key: Any, *args: Any, restarts: int = 0) -> None:
        """Run ``run(*args)`` on an idle actor; :meth:`next` returns it as ``key``."""
        if not self._idle:
            raise GarmentfwError("every worker is busy: wait for next() before submitting")
        actor = self._idle.pop()
        with span("submit"):
            future = actor.run.remote(*args)
        self._flight[future] = (actor, key, args, restarts)

    def next(self) -> Finished:
        """The next finished job (in completion order); a dead worker is replaced, its job rerun.

        Raises:
            GarmentfwError: A job killed its worker more than ``max_restarts`` times.

        """
        from ray.exceptions import ActorDiedError, RayActorError

        while True:
            with span("wait"):
                (done,), _ = self._ray.wait(list(self._flight), num_returns=1)
            actor, key, args, restarts = self._flight.pop(done)
            try:
                with span("transfer"):
                    result = self._ray.get(done)
            except (RayActorError, ActorDiedError) as error:
                self._ray.kill(actor, no_restart=True)
                self._idle.append(self._make())
                if restarts >= self.max_restarts:
                    cause = (str(error).strip().splitlines() or [type(error).__name__])[0]
                    raise GarmentfwError(f"job {key} killed its worker {restarts + 1} times "
                                         f"({cause[:200]}); run it alone with num_workers=1 "
                                         "to see the error") from None
                self.submit(key, *args, restarts=restarts + 1)
                continue
            self._idle.append(actor)
            return Finished(key, result, restarts)

    def close(self, method: str | None = "close") -> None:
        """Call ``method`` on the idle actors, then stop every actor (and a Ray started here)."""
        actors = [a for a, *_ in self._flight.values()] + self._idle
        if method:
            with contextlib.suppress(Exception):  # a worker that cannot close is killed below
                self._ray.get([getattr(a, method).remote() for a in self._idle], timeout=60)
        for actor in actors:
            self._ray.kill(actor)
        self._flight, self._idle = {}, []
        if self._started_here:
            self._ray.shutdown()
            self._started_here = False
