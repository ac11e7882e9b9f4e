"""The root config of a run (validated by Hydra as a structured schema)."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any

from garmentfw.types import ByValue
from garmentfw.validation import at_least, between, positive

__all__ = ["OnDiverge", "RunConfig", "SuccessConfig", "TrainConfig"]


class OnDiverge(enum.StrEnum, metaclass=ByValue):
    """What a run does when the simulation of an episode diverges (a ``SimulationError``)."""

    ERROR = "error"
    """The run stops with the simulator's one-line error (non-zero exit; the episodes
    recorded so far stay)."""
    STOP = "stop"
    """That episode ends where its last whole step left it, recorded with ``stopped:
    diverged: ...``, and the run goes on (an evaluation counts it as it stands)."""


@dataclass
class SuccessConfig:
    """The task's success condition: an episode terminates once it holds after a step."""

    metric: str = ""
    """Metric key compared, e.g. ``coverage`` (empty: only the step limit ends an episode)."""
    threshold: float = 0.95
    """Reached when the metric is at least this (at most, for a lower-is-better metric)."""


@dataclass
class TrainConfig:
    """How ``garmentfw train`` trains the recipe's policy (docs/learning.md)."""

    env_steps: int = field(default=100_000, metadata=at_least(0, "steps"))
    """Environment steps (decisions) to collect in all (0: train on ``data`` only)."""
    batch_size: int = field(default=32, metadata=at_least(1))
    """Transitions per learner update."""
    updates_per_step: float = field(default=1.0, metadata=positive())
    """Learner updates per collected environment step."""
    warmup_steps: int = field(default=32, metadata=at_least(1, "steps"))
    """Transitions in the buffer before the first update."""
    buffer_capacity: int = field(default=10_000, metadata=at_least(1))
    """Replay buffer size, transitions (its real size: the oldest are overwritten)."""
    buffer_on_disk: bool = False
    """Keep the buffer in memory-mapped files under the run directory instead of in memory."""
    push_every_updates: int = field(default=10, metadata=at_least(1))
    """Updates between weight pushes to the rollout workers (K)."""
    checkpoint_every_episodes: int = field(default=50, metadata=at_least(1))
    """Episodes between checkpoints (and one at the end)."""
    record_share: float = field(default=1.0, metadata=between(0, 1))
    """Share of the training episodes the recorder keeps (1: all; a training run is a dataset)."""
    data: list[str] = field(default_factory=list)
    """Recorded runs (MCAP run directories, folders or files) whose steps fill the replay buffer
    before the first rollout; actions not chosen on the policy's transform set are encoded onto
    it (:mod:`garmentfw.learning.offline`)."""
    data_max_error_px: float = field(default=3.0, metadata=positive("px"))
    """A recorded action is kept when its nearest action of the transform set lies within this
    many observation pixels of it (3 px: about 3.5 cm on the stored 128 x 128 camera)."""
    offline_updates: int = field(default=0, metadata=at_least(0))
    """Learner updates on the ``data`` alone before the first rollout."""
    resume_from: str = ""
    """A checkpoint folder, or a training run directory (its latest checkpoint), to continue."""
    learner: str = ""
    """Registered learner; empty: the one registered under the policy's name, built with the
    policy's config."""
    tensorboard: bool = True
    """Write TensorBoard scalars under ``<run_dir>/tensorboard`` (when tensorboard is installed)."""
    holdout_share: float = field(default=0.1, metadata=between(0, 1))
    """Share of the transitions (offline data and rollouts) held out of training: the learner
    never trains on them, and each head's error on them is compared with the mean predictor's
    (:mod:`garmentfw.learning.heldout`). Chosen by a hash of (seed, episode, step): the same
    transitions whatever the worker count, and again after a resume. 0: none."""
    holdout_capacity: int = field(default=500, metadata=at_least(1))
    """Held-out transitions kept (the newest)."""
    holdout_every_updates: int = field(default=100, metadata=at_least(1))
    """Updates between two held-out checks (each a forward pass over ``holdout_eval_size``)."""
    holdout_eval_size: int = field(default=128, metadata=at_least(1))
    """Held-out transitions each check evaluates (the newest)."""
    holdout_warmup_updates: int = field(default=500, metadata=at_least(0))
    """Updates after which a head that predicts its held-out targets no better than their
    training mean is reported as a warning (once per head and run)."""
    learner_threads: int = field(default=0, metadata=at_least(0))
    """Compute threads of the learner (torch intra-op). 0: with Ray workers on a local
    cluster, the CPUs they leave free, at least one (a learner with two threads on cores that
    two workers keep busy waits for its second thread at every operation); otherwise torch's
    default."""


@dataclass
class RunConfig:
    """Top-level keys of every recipe; the component groups fill the ``Any`` fields."""

    seed: int = field(default=0, metadata=at_least(0))
    """Run seed: episode i uses tasks and policy randomness derived from (seed, i)."""
    episodes: int | None = field(default=1, metadata=at_least(1))
    """Number of episodes; None: every task of an ordered task set (1 for a sampled one)."""
    max_steps: int = field(default=10, metadata=at_least(1))
    """Decisions per episode (the step limit: Gymnasium's ``truncated``)."""
    success: SuccessConfig = field(default_factory=SuccessConfig)
    """When an episode terminates early (Gymnasium's ``terminated``)."""
    num_workers: int = field(default=1, metadata=at_least(1))
    """Rollout workers (Ray actors, each with its own simulator); 1 runs in this process."""
    ray_address: str = ""
    """Ray cluster to run the workers on (``ray://host:10001`` or ``auto``); empty: local."""
    on_diverge: OnDiverge = OnDiverge.ERROR
    """``error``: a diverging simulation ends the run; ``stop``: it ends its episode only."""
    dense: bool = False
    """Record frames sampled during each primitive (smooth playback), not only step ends."""
    snapshots: bool = True
    """Write a before/after PNG of each step into ``<run_dir>/snapshots``."""
    metrics: list[str] = field(default_factory=list)
    """Names of the metrics measured on every state."""
    sim: Any = None
    task: Any = None
    policy: Any = None
    reward: Any = None
    recorder: Any = None
    primitives: Any = field(default_factory=dict)
    train: TrainConfig = field(default_factory=TrainConfig)
    """Training settings (used by ``garmentfw train`` only)."""
