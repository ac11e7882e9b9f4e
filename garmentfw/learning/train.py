"""The training loop of ``garmentfw train``: rollouts into the buffer, learner updates, checkpoints.

Per finished episode: its transitions go into the replay buffer; the learner then makes as
many updates as ``updates_per_step`` times the environment steps collected so far asks for
(once the buffer holds ``warmup_steps``); every ``push_every_updates`` updates the workers get
the new weights with their next episode; a ``holdout_share`` of the transitions is held out
of the buffer, and every ``holdout_every_updates`` updates each head's error on them is logged
against the mean predictor's (:mod:`garmentfw.learning.heldout`); every
``checkpoint_every_episodes`` episodes (and at
the end) ``checkpoints/latest`` is rewritten with the learner, the buffer, the sampling
generator and the counters. The end also writes ``checkpoints/final`` (weights and config only:
what a policy loads, ``policy.checkpoint=<run_dir>/checkpoints/final``). A checkpoint's
config holds the resolved config of the run that began the training (``run``: its
``train.data`` and settings, whichever run wrote the checkpoint) and every resume since
(``resumes``: the checkpoint it continued, its run directory, its first environment step).
SIGINT or SIGTERM stops a run cleanly (:class:`garmentfw.rollout.signals.StopRequest`): the
episode in hand is finished, ``checkpoints/latest`` written and
:class:`garmentfw.errors.Interrupted` raised with the resume command.

With one worker (``num_workers=1``) the episodes run here in order and a run is reproducible:
resuming from a checkpoint (``train.resume_from``) continues with the same next episodes,
actions and batches as the uninterrupted run. With Ray workers episodes finish in any order.

The run directory holds ``config.yaml``, ``run.json`` (status, seed, versions),
``train_log.jsonl`` (one line per episode), ``checkpoints/``, ``episodes/`` (the recorded
training episodes) and ``tensorboard/``.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from garmentfw.config import build
from garmentfw.config.checks import FINAL, LATEST, latest_checkpoint
from garmentfw.config.schema import TrainConfig
from garmentfw.core import Reward, TaskSampler, TaskSet, seeded_rng
from garmentfw.errors import ConfigError, Interrupted
from garmentfw.learning.buffer import ReplayBuffer
from garmentfw.learning.heldout import (
    check_heads,
    factors_by_rule,
    is_held_out,
    log_row,
    saved_factors,
    unlearned_heads,
    warning_text,
)
from garmentfw.learning.learner import CheckedLearner, Learner, LearnerState, SpatialLearner
from garmentfw.learning.rollouts import EpisodeOutcome, Job, LocalRollouts, RayRollouts
from garmentfw.learning.schedule import EpsilonSchedule
from garmentfw.learning.transitions import Transition
from garmentfw.registry import ComponentKind
from garmentfw.rollout.provenance import git_revision, versions
from garmentfw.rollout.rundir import mark_failed, mark_finished, prepare_run_dir, write_status
from garmentfw.rollout.signals import StopRequest
from garmentfw.timing import SPAN_PREFIX, merge, span, take
from garmentfw.types import TaskSpec

__all__ = ["Progress", "latest_checkpoint", "learner_threads", "train"]

PUSHED = "pushed."
"""Prefix, in a full checkpoint's weights, of the weights the workers were last given."""


@dataclass
class Progress:
    """Counters of a training run (saved in every checkpoint)."""

    env_steps: int = 0
    """Environment steps collected (transitions added)."""
    updates: int = 0
    """Learner updates done."""
    episodes: int = 0
    """Episodes finished (the next episode's index)."""
    since_push: int = 0
    """Updates since the workers last got weights."""
    offline_updates: int = 0
    """Updates made on ``train.data`` alone before the first rollout (part of ``updates``)."""


def _learner(settings: TrainConfig, policy_node: Mapping[str, Any]) -> Learner:
    """The configured learner, or the one registered under the policy's name with its config."""
    name = settings.learner or str(policy_node.get("name", ""))
    node = {**policy_node, "name": name}
    try:
        return build(ComponentKind.LEARNER, node)
    except ConfigError as error:
        raise ConfigError(f"no learner for policy '{policy_node.get('name')}': {error}") from None


class _Split:
    """Sends each transition to the replay buffer or, for a held-out share, the held-out buffer."""

    def __init__(self, settings: TrainConfig, seed: int, buffer: ReplayBuffer,
                 holdout: ReplayBuffer) -> None:
        self.share, self.seed, self.buffer, self.holdout = settings.holdout_share, seed, buffer, holdout

    def extend(self, transitions: Iterable[Transition]) -> None:
        for t in transitions:
            held = is_held_out(self.seed, t.episode_id, t.step_index, self.share)
            (self.holdout if held else self.buffer).add(t)


def _load_data(settings: TrainConfig, learner: Learner, buffer: ReplayBuffer, reward: Reward,
               split: _Split) -> dict[str, Any]:
    """Fill the buffer from ``train.data``; returns the data's summary for the log."""
    if not settings.data:
        return {}
    from garmentfw.learning.offline import load_offline

    if isinstance(learner, SpatialLearner):
        data = load_offline(settings.data, learner.transforms, kinds=learner.kinds,
                            max_error_px=settings.data_max_error_px, reward=reward)
    else:
        data = load_offline(settings.data, None, max_error_px=settings.data_max_error_px,
                            reward=reward)
    if len(data.transitions) > buffer.capacity:
        raise ConfigError(
            f"train.data holds {len(data.transitions)} transitions, more than "
            f"train.buffer_capacity={buffer.capacity}; raise the capacity or give fewer runs")
    split.extend(data.transitions)
    return data.summary()


def _offline_updates(settings: TrainConfig, learner: Learner, buffer: ReplayBuffer,
                     rng: np.random.Generator, progress: Progress, stop: StopRequest
                     ) -> dict[str, float]:
    """The updates on ``train.data`` alone still due (all, or the rest after a resume).

    Stops early, between two updates, when a stop was requested. Returns the mean losses.
    """
    losses = []
    with tqdm(total=settings.offline_updates, initial=progress.offline_updates, desc="offline",
              unit="update", disable=None) as bar:
        while progress.offline_updates < settings.offline_updates and stop.signal is None:
            losses.append(learner.update(buffer.sample(settings.batch_size, rng)))
            progress.updates += 1
            progress.offline_updates += 1
            progress.since_push += 1
            bar.update()
    return _mean(losses)


def learner_threads(setting: int, workers: int, address: str) -> int:
    """The learner's compute threads (``train.learner_threads``; 0: leave torch's default).

    ``setting`` 0 with workers on a local Ray cluster: the CPUs they leave free, at least one.
    """
    if setting > 0:
        return setting
    if workers > 1 and not address:
        return max(1, (os.cpu_count() or 1) - workers)
    return 0


def _task(sampler: TaskSampler, seed: int, index: int) -> TaskSpec:
    """Training episode ``index``'s task: sampled from the stream (seed, index), or cycled."""
    if isinstance(sampler, TaskSet) and len(sampler) > 0:
        return sampler[index % len(sampler)]
    return sampler.sample(seeded_rng(seed, index))


def _mean(rows: list[Mapping[str, float]]) -> dict[str, float]:
    keys = sorted({k for row in rows for k in row})
    return {k: float(np.mean([row[k] for row in rows if k in row])) for k in keys}


class _Log:
    """``train_log.jsonl`` and, when tensorboard is installed and asked for, its scalars."""

    def __init__(self, run_dir: Path, tensorboard: bool) -> None:
        self.file = (run_dir / "train_log.jsonl").open("a")
        self.writer: Any = None
        if tensorboard:
            try:
                from torch.utils.tensorboard import SummaryWriter
            except (ImportError, ModuleNotFoundError):
                self.writer = None
            else:
                self.writer = SummaryWriter(str(run_dir / "tensorboard"))

    def write(self, row: Mapping[str, Any]) -> None:
        self.file.write(json.dumps(row) + "\n")
        self.file.flush()
        if self.writer is not None:
            for key, value in row.items():
                if isinstance(value, int | float) and key != "env_steps":
                    self.writer.add_scalar(key, value, row["env_steps"])

    def close(self) -> None:
        self.file.close()
        if self.writer is not None:
            self.writer.close()


def train(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Train the recipe's policy into ``run_dir``; returns the final counters and losses.

    Raises:
        ConfigError: The policy cannot be trained, or the resume point is missing.

    """
    prepare_run_dir(run_dir)
    resolved = {str(k): v for k, v in dict(OmegaConf.to_container(cfg, resolve=True)).items()}  # type: ignore[arg-type]
    seed, workers = int(cfg.seed), int(cfg.num_workers)
    settings = TrainConfig(**resolved.get("train", {}))
    provenance: dict[str, Any] = {"seed": seed, "versions": versions(), "git_revision": git_revision(),
                                  "num_workers": workers, "kind": "train"}
    write_status(run_dir, provenance, "running")
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    try:
        summary = _train(resolved, run_dir, settings, seed, workers, str(cfg.ray_address))
    except BaseException as error:
        mark_failed(run_dir, provenance, error)
        raise
    mark_finished(run_dir, provenance)
    return summary


def _train(resolved: dict[str, Any], run_dir: Path, settings: TrainConfig, seed: int,
           workers: int, address: str) -> dict[str, Any]:
    with StopRequest() as stop:
        return _Run(resolved, run_dir, settings, seed, workers, address, stop).run()


class _Run:
    """One training run's state and its steps: resume, offline updates, rollouts, checkpoints."""

    def __init__(self, resolved: dict[str, Any], run_dir: Path, settings: TrainConfig, seed: int,
                 workers: int, address: str, stop: StopRequest) -> None:
        import torch

        self.resolved, self.run_dir, self.settings, self.seed = resolved, run_dir, settings, seed
        self.workers, self.address, self.stop = workers, address, stop
        self.policy_node = dict(resolved["policy"])
        # the offline updates run before any worker starts: every core is the learner's then
        torch.set_num_threads(settings.learner_threads or os.cpu_count() or 1)
        self.learner = _learner(settings, self.policy_node)
        self.sampler: TaskSampler = build(ComponentKind.TASK_SAMPLER, resolved["task"])
        self.buffer_dir = run_dir / "buffer" if settings.buffer_on_disk else None
        self.buffer = ReplayBuffer(settings.buffer_capacity, directory=self.buffer_dir)
        self.holdout = ReplayBuffer(settings.holdout_capacity)
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 0x7B]))
        self.progress = Progress()
        self.pushed: dict[str, Any] = {}  # the weights the workers ran with at the resume point
        self.last: dict[str, float] = {}  # the latest update's losses, logged with every episode
        self.checked: dict[str, float] = {}  # the latest held-out check, logged with every episode
        self.warned: list[str] = []  # heads already reported as unlearned
        self.scales: dict[str, Any] = {}  # rule -> the maps' factors from the latest held-out check
        node = self.policy_node
        self.schedule = EpsilonSchedule.of_policy(node)
        self.max_steps = int(resolved.get("max_steps", 10))
        self.weights: Mapping[str, Any] = {}
        self.next_index, self.in_flight_steps = 0, 0
        self.written_at: int | None = None  # episodes done at the last full checkpoint of this run
        self.origin: dict[str, Any] = resolved  # the config of the run that began the training
        self.resumes: list[dict[str, Any]] = []  # where and when it was resumed
        if settings.resume_from:
            self._resume(settings.resume_from)
        self.split = _Split(settings, seed, self.buffer, self.holdout)

    def _resume(self, source: str) -> None:
        """Continue from a saved full checkpoint: learner, buffers, generators, counters."""
        import torch

        from garmentfw.learning.checkpoint import load_checkpoint

        saved = load_checkpoint(latest_checkpoint(source), buffer_directory=self.buffer_dir)
        self.learner.load_state(LearnerState(
            weights={k: v for k, v in saved.learner.weights.items() if not k.startswith(PUSHED)},
            optimizer=saved.learner.optimizer))
        self.buffer = saved.buffer or self.buffer
        self.holdout = saved.holdout or self.holdout
        self.rng = saved.numpy_rng()
        if saved.torch_rng_state is not None:
            torch.set_rng_state(saved.torch_rng_state)
        self.progress = Progress(**saved.config["progress"])
        self.last = dict(saved.config.get("losses", {}))  # logged until the first update here
        self.checked = dict(saved.config.get("holdout", {}))
        self.warned = list(saved.config.get("warned_heads", []))
        self.scales = saved_factors(saved.config.get("head_scales") or {})
        self.pushed = {k.removeprefix(PUSHED): v for k, v in saved.learner.weights.items()
                       if k.startswith(PUSHED)}
        self.origin = dict(saved.config.get("run") or self.resolved)
        self.resumes = [*saved.config.get("resumes", []),
                        {"from": str(source), "run_dir": str(self.run_dir),
                         "env_steps": self.progress.env_steps}]

    def check(self) -> None:
        """The held-out check of every head; warns once per head that learned nothing."""
        if not isinstance(self.learner, CheckedLearner):
            return
        checks = check_heads(self.learner, self.holdout, self.buffer, self.settings.holdout_eval_size)
        self.checked.clear()
        self.checked.update(log_row(checks))
        self.scales = factors_by_rule(checks)
        if self.progress.updates < self.settings.holdout_warmup_updates:
            return
        flagged = unlearned_heads(checks)
        for result in checks:
            if result.head in flagged and result.head not in self.warned:
                self.warned.append(result.head)
                tqdm.write(warning_text(result, self.progress.updates), file=sys.stderr)

    def checkpoint(self, name: str, *, full: bool) -> None:
        """Write ``checkpoints/<name>`` (full: everything a resume needs; else weights only)."""
        import torch

        from garmentfw.learning.checkpoint import save_checkpoint

        config = {"progress": self.progress.__dict__, "run": self.origin, "resumes": self.resumes,
                  "env_steps": self.progress.env_steps, "losses": self.last,
                  "holdout": self.checked, "warned_heads": self.warned,
                  "head_scales": self.scales}
        state = self.learner.state()
        if full:  # the weights the workers run with, so a resumed run hands out the same
            state = LearnerState(weights={**state.weights,
                                          **{PUSHED + k: v for k, v in self.weights.items()}},
                                 optimizer=state.optimizer)
        save_checkpoint(self.run_dir / "checkpoints" / name, state, step=self.progress.updates,
                        schedule=self.schedule, config=config, rng=self.rng if full else None,
                        torch_rng=torch.default_generator if full else None,
                        buffer=self.buffer if full else None,
                        holdout=self.holdout if full else None, overwrite=True)
        if full:
            self.written_at = self.progress.episodes

    def offline(self) -> dict[str, Any]:
        """Load ``train.data`` (a new run) and make the offline updates still due.

        Returns the offline log row's fields (empty when there was nothing offline to do).
        """
        settings, progress = self.settings, self.progress
        row: dict[str, Any] = {}
        if not settings.resume_from:
            row = _load_data(settings, self.learner, self.buffer,
                             build(ComponentKind.REWARD, self.resolved["reward"]), self.split)
        # before the first episode the buffers hold train.data alone (of this run or the resumed)
        due = (progress.env_steps == 0 and len(self.buffer) + len(self.holdout) > 0
               and progress.offline_updates < settings.offline_updates)
        if due:
            row.update(_offline_updates(settings, self.learner, self.buffer, self.rng, progress,
                                        self.stop))
            self.pushed = {}  # the workers start from the weights after the offline updates
        if row and self.stop.signal is None:
            self.check()
            row.update(self.checked)
        return row

    def run(self) -> dict[str, Any]:
        """Offline updates, then the rollouts; checkpoints; returns the final counters."""
        import torch

        offline = self.offline()
        rollouts: LocalRollouts | RayRollouts | None = None
        log = _Log(self.run_dir, self.settings.tensorboard)
        try:
            threads = learner_threads(self.settings.learner_threads, self.workers, self.address)
            if threads:
                torch.set_num_threads(threads)
            if self.stop.signal is None and self.progress.env_steps < self.settings.env_steps:
                config = {**self.resolved, "policy": {**self.policy_node, "explore": True}}
                rollouts = (RayRollouts(config, self.run_dir, self.settings.record_share,
                                        self.workers, address=self.address)
                            if self.workers > 1 else
                            LocalRollouts(config, self.run_dir, self.settings.record_share))
                self.stop.install()  # after Ray's init, which sets its own SIGTERM handler
            if offline and self.stop.signal is None:
                log.write({"env_steps": 0, "updates": self.progress.updates, "phase": "offline",
                           "buffer_size": len(self.buffer),
                           "buffer_mib": self.buffer.memory_bytes() / 2**20,
                           "holdout_size": len(self.holdout), **offline})
            self.weights = self.pushed or self.learner.policy_weights()
            self.next_index = self.progress.episodes
            try:
                self._rollouts(rollouts, log)
            except KeyboardInterrupt:
                if self.stop.signal is None or self.stop.forced:
                    raise
            if self.stop.signal is not None:
                if self.written_at != self.progress.episodes:
                    self.checkpoint(LATEST, full=True)
                raise self._interrupted()
            if self.written_at != self.progress.episodes:  # not written after the last episode
                self.checkpoint(LATEST, full=True)
            self.checkpoint(FINAL, full=False)
        finally:
            log.close()
            if rollouts is not None:
                rollouts.close()
        return {"progress": self.progress.__dict__, "losses": self.last, "holdout": self.checked,
                "unlearned_heads": self.warned,
                "checkpoint": str(self.run_dir / "checkpoints" / FINAL)}

    def _interrupted(self) -> Interrupted:
        done = self.progress
        return Interrupted(
            f"{self.stop.signal} at {done.env_steps} env steps ({done.episodes} episodes, "
            f"{done.updates} updates); {self.run_dir / 'checkpoints' / LATEST} holds them: resume "
            f"with the same garmentfw train command and train.resume_from={self.run_dir} "
            "hydra.run.dir=NEW_DIR", exit_code=self.stop.exit_code)

    def _submit(self, rollouts: LocalRollouts | RayRollouts) -> None:
        """Hand out every job the free slots and the step budget allow."""
        while (rollouts.pending() < rollouts.slots
               and self.progress.env_steps + self.in_flight_steps < self.settings.env_steps):
            job = Job(index=self.next_index, task=_task(self.sampler, self.seed, self.next_index),
                      seed=self.seed, env_steps=self.progress.env_steps,
                      head_scales=dict(self.scales))
            rollouts.submit(job, self.weights)
            self.next_index += 1
            self.in_flight_steps += self.max_steps

    def _rollouts(self, rollouts: LocalRollouts | RayRollouts | None, log: _Log) -> None:
        """Episodes until the step budget is spent (or a stop is requested)."""
        take()  # the spans of this run only: drop what this process timed before it
        if rollouts is None:
            return
        self._submit(rollouts)
        started, first_step = time.perf_counter(), self.progress.env_steps
        with tqdm(total=self.settings.env_steps, initial=self.progress.env_steps, unit="step",
                  desc="train", disable=None) as bar:
            while rollouts.pending():
                with self.stop.interruptible():
                    outcome: EpisodeOutcome = rollouts.next()
                self.in_flight_steps -= self.max_steps
                row = self._episode(outcome, started, first_step)
                with span("log"):
                    log.write(row)
                bar.update(len(outcome.transitions))
                bar.set_postfix(updates=self.progress.updates,
                                loss=f"{self.last.get('loss', math.nan):.4f}",
                                eps=f"{row['epsilon']:.2f}", steps_s=f"{row['steps_per_s']:.2f}",
                                refresh=False)
                if self.progress.episodes % self.settings.checkpoint_every_episodes == 0:
                    with span("checkpoint"):
                        self.checkpoint(LATEST, full=True)
                if self.stop.signal is not None:
                    return
                self._submit(rollouts)

    def _episode(self, outcome: EpisodeOutcome, started: float, first_step: int) -> dict[str, Any]:
        """Add a finished episode, make the updates it makes due, push; returns its log row."""
        settings, progress = self.settings, self.progress
        with span("buffer"):
            self.split.extend(outcome.transitions)
        progress.env_steps += len(outcome.transitions)
        progress.episodes += 1
        losses = []
        if len(self.buffer) >= max(settings.warmup_steps, settings.batch_size):
            online = progress.updates - progress.offline_updates
            due = math.floor(progress.env_steps * settings.updates_per_step) - online
            for _ in range(max(0, due)):
                with span("update"):
                    with span("sample"):
                        sampled = self.buffer.sample(settings.batch_size, self.rng)
                    losses.append(self.learner.update(sampled))
                progress.updates += 1
                progress.since_push += 1
                if progress.updates % settings.holdout_every_updates == 0:
                    with span("holdout"):
                        self.check()
        if progress.since_push >= settings.push_every_updates:
            with span("push"):
                self.weights, progress.since_push = self.learner.policy_weights(), 0
        self.last = _mean(losses) if losses else self.last
        elapsed = time.perf_counter() - started
        row = {"env_steps": progress.env_steps, "updates": progress.updates,
               "episode": outcome.index, "epsilon": self.schedule.value(progress.env_steps),
               "coverage_initial": outcome.initial.get("coverage", math.nan),
               "coverage_final": outcome.final.get("coverage", math.nan),
               "delta_r_cik": float(sum(t.reward_terms.get("delta_r_cik", 0.0)
                                        for t in outcome.transitions)),
               "buffer_size": len(self.buffer), "buffer_mib": self.buffer.memory_bytes() / 2**20,
               "restarts": outcome.restarts, "error": outcome.error, "worker": outcome.worker,
               "episode_wall_s": outcome.wall_time_s, "wall_s": elapsed,
               "steps_per_s": (progress.env_steps - first_step) / max(elapsed, 1e-9),
               "holdout_size": len(self.holdout), **self.last, **self.checked,
               **{f"head_scale_{rule}_{k}": v for rule, factors in self.scales.items()
                  for k, v in factors.items()},
               **{f"map_spread_{k}": v for k, v in outcome.map_spread.items()}}
        # the episode's parts on its worker and the driver's since the last row (seconds)
        timings = merge(take(), dict(outcome.timings))
        row.update({SPAN_PREFIX + name: value for name, value in sorted(timings.items())})
        return row
