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
what a policy loads, ``policy.checkpoint=<run_dir>/checkpoints/final``).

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
from garmentfw.config.schema import TrainConfig
from garmentfw.core import Reward, TaskSampler, TaskSet, seeded_rng
from garmentfw.errors import ConfigError
from garmentfw.learning.buffer import ReplayBuffer
from garmentfw.learning.heldout import check_heads, is_held_out, log_row, unlearned_heads, warning_text
from garmentfw.learning.learner import CheckedLearner, Learner, LearnerState, SpatialLearner
from garmentfw.learning.rollouts import EpisodeOutcome, Job, LocalRollouts, RayRollouts
from garmentfw.learning.schedule import EpsilonSchedule
from garmentfw.learning.transitions import Transition
from garmentfw.registry import ComponentKind
from garmentfw.rollout.provenance import git_revision, versions
from garmentfw.rollout.rundir import mark_failed, mark_finished, prepare_run_dir, write_status
from garmentfw.timing import SPAN_PREFIX, merge, span, take
from garmentfw.types import TaskSpec

__all__ = ["Progress", "latest_checkpoint", "learner_threads", "train"]

LATEST, FINAL = "latest", "final"
"""Checkpoint folder names under ``<run_dir>/checkpoints``."""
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


def latest_checkpoint(path: str | Path) -> Path:
    """A checkpoint folder, or a training run directory's ``checkpoints/latest``.

    Raises:
        ConfigError: Neither exists.

    """
    path = Path(path)
    for candidate in (path, path / "checkpoints" / LATEST):
        if (candidate / "checkpoint.json").is_file():
            return candidate
    raise ConfigError(f"train.resume_from = {str(path)!r} is neither a checkpoint folder nor a "
                      "training run directory with checkpoints/latest")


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


def _load_data(settings: TrainConfig, learner: Learner, buffer: ReplayBuffer,
               rng: np.random.Generator, progress: Progress, reward: Reward,
               split: _Split) -> dict[str, Any]:
    """Fill the buffer from ``train.data`` and make the offline updates; returns the log row."""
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
    losses = []
    for _ in tqdm(range(settings.offline_updates), desc="offline", unit="update", disable=None):
        losses.append(learner.update(buffer.sample(settings.batch_size, rng)))
        progress.updates += 1
        progress.offline_updates += 1
        progress.since_push += 1
    return {**data.summary(), **_mean(losses)}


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
    import torch

    from garmentfw.learning.checkpoint import load_checkpoint, save_checkpoint

    policy_node = dict(resolved["policy"])
    threads = learner_threads(settings.learner_threads, workers, address)
    if threads:
        torch.set_num_threads(threads)
    learner = _learner(settings, policy_node)
    rollout_config = {**resolved, "policy": {**policy_node, "explore": True}}
    sampler: TaskSampler = build(ComponentKind.TASK_SAMPLER, resolved["task"])
    buffer_dir = run_dir / "buffer" if settings.buffer_on_disk else None
    buffer = ReplayBuffer(settings.buffer_capacity, directory=buffer_dir)
    holdout = ReplayBuffer(settings.holdout_capacity)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0x7B]))
    progress, pushed = Progress(), {}
    last: dict[str, float] = {}  # the latest update's losses, logged with every episode
    checked: dict[str, float] = {}  # the latest held-out check, logged with every episode
    warned: list[str] = []  # heads already reported as unlearned
    if settings.resume_from:
        saved = load_checkpoint(latest_checkpoint(settings.resume_from), buffer_directory=buffer_dir)
        learner.load_state(LearnerState(
            weights={k: v for k, v in saved.learner.weights.items() if not k.startswith(PUSHED)},
            optimizer=saved.learner.optimizer))
        buffer = saved.buffer or buffer
        holdout = saved.holdout or holdout
        rng = saved.numpy_rng()
        if saved.torch_rng_state is not None:
            torch.set_rng_state(saved.torch_rng_state)
        progress = Progress(**saved.config["progress"])
        last = dict(saved.config.get("losses", {}))  # logged until the resumed run's first update
        checked = dict(saved.config.get("holdout", {}))
        warned = list(saved.config.get("warned_heads", []))
        pushed = {k.removeprefix(PUSHED): v for k, v in saved.learner.weights.items()
                  if k.startswith(PUSHED)}
    split = _Split(settings, seed, buffer, holdout)

    def check() -> None:
        """The held-out check of every head; warns once per head that learned nothing."""
        if not isinstance(learner, CheckedLearner):
            return
        checks = check_heads(learner, holdout, buffer, settings.holdout_eval_size)
        checked.clear()
        checked.update(log_row(checks))
        if progress.updates < settings.holdout_warmup_updates:
            return
        flagged = unlearned_heads(checks)
        for result in checks:
            if result.head in flagged and result.head not in warned:
                warned.append(result.head)
                tqdm.write(warning_text(result, progress.updates), file=sys.stderr)

    offline = ({} if settings.resume_from else
               _load_data(settings, learner, buffer, rng, progress,
                          build(ComponentKind.REWARD, resolved["reward"]), split))
    if offline:
        check()
        offline.update(checked)
    schedule = EpsilonSchedule(start=float(policy_node.get("epsilon_start", 1.0)),
                               half_life_steps=float(policy_node.get("epsilon_half_life_steps", 5000)),
                               floor=float(policy_node.get("epsilon_floor", 0.0)))
    rollouts: LocalRollouts | RayRollouts | None = None
    if progress.env_steps < settings.env_steps:
        rollouts = (RayRollouts(rollout_config, run_dir, settings.record_share, workers, address=address)
                    if workers > 1 else LocalRollouts(rollout_config, run_dir, settings.record_share))
    max_steps = int(resolved.get("max_steps", 10))
    log = _Log(run_dir, settings.tensorboard)
    if offline:
        log.write({"env_steps": 0, "updates": progress.updates, "phase": "offline",
                   "buffer_size": len(buffer), "buffer_mib": buffer.memory_bytes() / 2**20,
                   "holdout_size": len(holdout), **offline})
    weights = pushed if settings.resume_from and pushed else learner.policy_weights()
    next_index, in_flight_steps = progress.episodes, 0
    written_at: int | None = None  # episodes done at the last full checkpoint of this run
    started, first_step = time.perf_counter(), progress.env_steps

    def checkpoint(name: str, *, full: bool) -> None:
        config = {"progress": progress.__dict__, "run": resolved,
                  "env_steps": progress.env_steps, "losses": last, "holdout": checked,
                  "warned_heads": warned}
        state = learner.state()
        if full:  # the weights the workers run with, so a resumed run hands out the same
            state = LearnerState(weights={**state.weights,
                                          **{PUSHED + k: v for k, v in weights.items()}},
                                 optimizer=state.optimizer)
        save_checkpoint(run_dir / "checkpoints" / name, state, step=progress.updates,
                        schedule=schedule, config=config, rng=rng if full else None,
                        torch_rng=torch.default_generator if full else None,
                        buffer=buffer if full else None, holdout=holdout if full else None,
                        overwrite=True)

    def submit() -> None:
        nonlocal next_index, in_flight_steps
        assert rollouts is not None
        job = Job(index=next_index, task=_task(sampler, seed, next_index), seed=seed,
                  env_steps=progress.env_steps)
        rollouts.submit(job, weights)
        next_index += 1
        in_flight_steps += max_steps

    take()  # the spans of this run only: drop what this process timed before it
    try:
        while (rollouts is not None and rollouts.pending() < rollouts.slots
               and progress.env_steps + in_flight_steps < settings.env_steps):
            submit()
        with tqdm(total=settings.env_steps, initial=progress.env_steps, unit="step",
                  desc="train", disable=None) as bar:
            while rollouts is not None and rollouts.pending():
                outcome: EpisodeOutcome = rollouts.next()
                in_flight_steps -= max_steps
                with span("buffer"):
                    split.extend(outcome.transitions)
                progress.env_steps += len(outcome.transitions)
                progress.episodes += 1
                losses = []
                if len(buffer) >= max(settings.warmup_steps, settings.batch_size):
                    online = progress.updates - progress.offline_updates
                    due = math.floor(progress.env_steps * settings.updates_per_step) - online
                    for _ in range(max(0, due)):
                        with span("update"):
                            with span("sample"):
                                sampled = buffer.sample(settings.batch_size, rng)
                            losses.append(learner.update(sampled))
                        progress.updates += 1
                        progress.since_push += 1
                        if progress.updates % settings.holdout_every_updates == 0:
                            with span("holdout"):
                                check()
                if progress.since_push >= settings.push_every_updates:
                    with span("push"):
                        weights, progress.since_push = learner.policy_weights(), 0
                last = _mean(losses) if losses else last
                elapsed = time.perf_counter() - started
                row = {"env_steps": progress.env_steps, "updates": progress.updates,
                       "episode": outcome.index, "epsilon": schedule.value(progress.env_steps),
                       "coverage_initial": outcome.initial.get("coverage", math.nan),
                       "coverage_final": outcome.final.get("coverage", math.nan),
                       "delta_r_cik": float(sum(t.reward_terms.get("delta_r_cik", 0.0)
                                                for t in outcome.transitions)),
                       "buffer_size": len(buffer), "buffer_mib": buffer.memory_bytes() / 2**20,
                       "restarts": outcome.restarts, "error": outcome.error, "worker": outcome.worker,
                       "episode_wall_s": outcome.wall_time_s, "wall_s": elapsed,
                       "steps_per_s": (progress.env_steps - first_step) / max(elapsed, 1e-9),
                       "holdout_size": len(holdout), **last, **checked,
                       **{f"map_spread_{k}": v for k, v in outcome.map_spread.items()}}
                # the episode's parts on its worker and the driver's since the last row (seconds)
                timings = merge(take(), dict(outcome.timings))
                row.update({SPAN_PREFIX + name: value for name, value in sorted(timings.items())})
                with span("log"):
                    log.write(row)
                bar.update(len(outcome.transitions))
                bar.set_postfix(updates=progress.updates, loss=f"{last.get('loss', math.nan):.4f}",
                                eps=f"{row['epsilon']:.2f}", steps_s=f"{row['steps_per_s']:.2f}",
                                refresh=False)
                if progress.episodes % settings.checkpoint_every_episodes == 0:
                    with span("checkpoint"):
                        checkpoint(LATEST, full=True)
                    written_at = progress.episodes
                while (rollouts.pending() < rollouts.slots
                       and progress.env_steps + in_flight_steps < settings.env_steps):
                    submit()
        if written_at != progress.episodes:  # not written after the last episode already
            checkpoint(LATEST, full=True)
        checkpoint(FINAL, full=False)
    finally:
        log.close()
        if rollouts is not None:
            rollouts.close()
    return {"progress": progress.__dict__, "losses": last, "holdout": checked,
            "unlearned_heads": warned, "checkpoint": str(run_dir / "checkpoints" / FINAL)}
