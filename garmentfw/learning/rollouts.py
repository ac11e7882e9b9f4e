"""Training rollouts: workers that run exploring episodes and return their transitions.

A :class:`RolloutWorker` owns the components of the training recipe (simulator, policy copy,
primitives, reward, recorder: :class:`garmentfw.rollout.runner.EpisodeRunner`). Each job is one
episode ``(index, task, seed)`` with the learner's latest weights and environment-step count;
the worker returns the episode's transitions and a few numbers of it. Every episode goes
through the run's recorder unless it falls outside ``record_share``.

:class:`LocalRollouts` runs the jobs in this process, one at a time, in order (the
deterministic path). :class:`RayRollouts` keeps one job in flight per Ray actor on the pool that
evaluation uses too (:class:`garmentfw.rollout.pool.WorkerPool`): a worker that dies is
replaced and its episode run again from the start.
"""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np

from garmentfw.core import EpisodeSink
from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.learning.transitions import Transition
from garmentfw.rollout.forwarding import ForwardingSink
from garmentfw.rollout.pool import WorkerPool, check_shared_sinks, import_ray
from garmentfw.timing import span, take
from garmentfw.types import StepRecord, TaskSpec

__all__ = ["EpisodeOutcome", "HeadScaledPolicy", "Job", "LocalRollouts", "RayRollouts",
           "RolloutWorker", "TrainablePolicy", "recorded"]


@runtime_checkable
class TrainablePolicy(Protocol):
    """A policy a learner trains: it takes the learner's weights and step count."""

    env_steps: int
    """Environment steps of training so far (sets its exploration)."""

    def load_weights(self, weights: Mapping[str, Any]) -> None:
        """Load the learner's :meth:`~garmentfw.learning.Learner.policy_weights`."""
        ...


@runtime_checkable
class HeadScaledPolicy(Protocol):
    """A policy whose maps take the factors of the learner's held-out check (value-map policies)."""

    def set_head_scales(self, scales: Mapping[str, Any]) -> None:
        """Weight each head's map by its factor under the policy's rule.

        ``scales``: rule -> head name -> factor (:func:`garmentfw.learning.heldout.factors_by_rule`);
        1 for a name not given.
        """
        ...


@dataclass(frozen=True)
class Job:
    """One training episode to run."""

    index: int
    """Episode index in the training run (its task and seed derive from it)."""
    task: TaskSpec
    """The task."""
    seed: int
    """The run seed."""
    env_steps: int
    """The learner's environment-step count when the job was handed out."""
    head_scales: Mapping[str, Any] = field(default_factory=dict)
    """Rule -> head name -> factor of its map (:func:`garmentfw.learning.heldout.factors_by_rule`)."""


@dataclass(frozen=True, eq=False)
class EpisodeOutcome:
    """What a worker returns of one episode."""

    index: int
    """Episode index."""
    transitions: tuple[Transition, ...]
    """One per step."""
    initial: Mapping[str, float]
    """Metrics of the first observation."""
    final: Mapping[str, float]
    """Metrics after the last step."""
    recording: str | None
    """The recorded file, when the episode was recorded."""
    wall_time_s: float
    """Seconds the episode took on its worker."""
    restarts: int = 0
    """Times its worker died and the episode was run again."""
    error: str | None = None
    """The one-line error that ended the episode early (its steps so far are kept), or None."""
    worker: str = ""
    """``host:pid`` of the process that ran it (which node of a cluster, which worker)."""
    timings: Mapping[str, float] = field(default_factory=dict)
    """The worker's :mod:`garmentfw.timing` totals of the episode (span path -> seconds)."""
    map_spread: Mapping[str, float] = field(default_factory=dict)
    """Map name -> mean over the episode's greedy decisions of the map's spread over the valid
    pixels (``info["map_spread"]`` of :class:`garmentfw.valuemaps.ValueMapPolicy`)."""


def recorded(index: int, share: float) -> bool:
    """Whether training episode ``index`` is recorded when a ``share`` in [0, 1] of them is.

    Evenly spread: episode i is recorded when ``floor((i + 1) share) > floor(i share)``.
    """
    return int((index + 1) * share) > int(index * share)


class _Keep(ForwardingSink):
    """Keeps each step's transition and forwards the episode to ``inner`` (or nowhere)."""

    def __init__(self, inner: EpisodeSink | None) -> None:
        super().__init__(inner)
        self.transitions: list[Transition] = []
        self.spreads: list[Mapping[str, float]] = []

    def write(self, step: StepRecord) -> None:
        with span("transition"):
            self.transitions.append(Transition.from_step(step))
        spread = step.action.info.get("map_spread")
        if isinstance(spread, Mapping):
            self.spreads.append(spread)
        super().write(step)

    def map_spread(self) -> dict[str, float]:
        """Map name -> the mean spread of the greedy decisions kept so far."""
        names = sorted({name for spread in self.spreads for name in spread})
        return {name: float(np.mean([s[name] for s in self.spreads if name in s])) for name in names}


class RolloutWorker:
    """Runs training episodes with the run's components (one simulator, one policy copy)."""

    def __init__(self, resolved: Mapping[str, Any], run_dir: str, record_share: float = 1.0) -> None:
        from garmentfw.rollout.runner import EpisodeRunner

        self.runner = EpisodeRunner(resolved, Path(run_dir))
        self.record_share = record_share
        self.name = f"{socket.gethostname()}:{os.getpid()}"
        policy = self.runner.policy
        if not isinstance(policy, TrainablePolicy):
            raise ConfigError(f"policy {type(policy).__name__} cannot be trained: it has no "
                              "load_weights() and env_steps (choose a learned policy, e.g. "
                              "policy=apsnet)")
        self.policy: TrainablePolicy = policy

    def run(self, job: Job, weights: Mapping[str, Any] | None) -> EpisodeOutcome:
        """Run one episode with ``weights`` (None: keep the current ones)."""
        if weights is not None:
            self.policy.load_weights(weights)
        if isinstance(self.policy, HeadScaledPolicy):
            self.policy.set_head_scales(job.head_scales)
        self.policy.env_steps = job.env_steps
        keep = _Keep(self.runner.sink if recorded(job.index, self.record_share) else None)
        started = time.perf_counter()
        try:
            result = self.runner.run(job.index, job.task, job.seed, sink=keep)
        except GarmentfwError as error:  # e.g. the garment left the workspace: keep what was done
            return EpisodeOutcome(index=job.index, transitions=tuple(keep.transitions), initial={},
                                  final={}, recording=None,
                                  wall_time_s=time.perf_counter() - started, error=str(error),
                                  worker=self.name, timings=take(), map_spread=keep.map_spread())
        final = result.step_metrics[-1] if result.step_metrics else result.initial_metrics
        return EpisodeOutcome(index=job.index, transitions=tuple(keep.transitions),
                              initial=dict(result.initial_metrics), final=dict(final),
                              recording=result.recording, wall_time_s=result.wall_time_s,
                              worker=self.name, timings=take(), map_spread=keep.map_spread())

    def close(self) -> None:
        """Close the simulator."""
        self.runner.close()


class LocalRollouts:
    """Jobs run here, one at a time, in the order they were submitted."""

    def __init__(self, resolved: Mapping[str, Any], run_dir: Path, record_share: float) -> None:
        self.worker = RolloutWorker(resolved, str(run_dir), record_share)
        self._queue: list[tuple[Job, Mapping[str, Any] | None]] = []

    @property
    def slots(self) -> int:
        """Jobs that may be in flight at once."""
        return 1

    def submit(self, job: Job, weights: Mapping[str, Any] | None) -> None:
        """Queue a job."""
        self._queue.append((job, weights))

    def pending(self) -> int:
        """Jobs submitted and not yet returned."""
        return len(self._queue)

    def next(self) -> EpisodeOutcome:
        """Run the oldest job."""
        job, weights = self._queue.pop(0)
        return self.worker.run(job, weights)

    def close(self) -> None:
        """Close the worker."""
        self.worker.close()


class RayRollouts:
    """One job in flight per Ray actor; a dead actor is replaced and its job rerun.

    The pool is :class:`garmentfw.rollout.pool.WorkerPool`, evaluation's too.
    """

    def __init__(self, resolved: Mapping[str, Any], run_dir: Path, record_share: float,
                 num_workers: int, *, address: str = "", worker: type = RolloutWorker) -> None:
        check_shared_sinks(resolved)
        self._pool = WorkerPool(worker, (dict(resolved), str(run_dir), record_share), num_workers,
                                address=address)
        self._ray = import_ray()
        self._slots = num_workers

    @property
    def slots(self) -> int:
        """Jobs that may be in flight at once (one per worker)."""
        return self._slots

    def submit(self, job: Job, weights: Mapping[str, Any] | None) -> None:
        """Hand a job to an idle worker (``weights`` are put in the object store once)."""
        with span("submit"):
            ref = self._ray.put(dict(weights)) if weights is not None else None
        self._pool.submit(job, job, ref)

    def pending(self) -> int:
        """Jobs in flight."""
        return self._pool.pending()

    def next(self) -> EpisodeOutcome:
        """The next finished episode (in completion order); a dead worker is replaced."""
        finished = self._pool.next()
        outcome: EpisodeOutcome = finished.result
        if finished.restarts:
            outcome = EpisodeOutcome(**{**outcome.__dict__, "restarts": finished.restarts})
        return outcome

    def close(self) -> None:
        """Close and stop every worker (and the local Ray cluster started here)."""
        self._pool.close()
