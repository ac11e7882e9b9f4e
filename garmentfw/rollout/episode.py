"""The episode loop, in one place (each step is :func:`garmentfw.rollout.step.take_step`)."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from garmentfw.core import EpisodeSink, Metric, Policy, Primitive, Reward, Simulator
from garmentfw.errors import ConfigError, StopEpisode
from garmentfw.rollout.step import Success, measure, plain, take_step
from garmentfw.timing import span
from garmentfw.types import (
    EpisodeMeta,
    Frame,
    PrimitiveKind,
    StepRecord,
)

__all__ = ["EpisodeResult", "Success", "measure", "plain", "run_episode"]


@dataclass(frozen=True)
class EpisodeResult:
    """Summary of one episode: the metrics before the first step and after each step."""

    meta: EpisodeMeta
    initial_metrics: Mapping[str, float]
    step_metrics: tuple[Mapping[str, float], ...]
    rewards: tuple[float, ...]
    primitives: tuple[str, ...]
    wall_time_s: float
    recording: str | None = None
    extras: Mapping[str, float] = field(default_factory=dict)
    terminated: bool = False
    """The success condition ended the episode (before or at the step limit)."""
    reachable: tuple[bool, ...] = ()
    """Per step: the arms followed the whole trajectory."""
    stopped: str | None = None
    """Why the policy ended the episode early (:class:`garmentfw.errors.StopEpisode`), else None.

    No valid action (a fling-only policy on a garment too small to fling), or its task done.
    """


def run_episode(
    *,
    sim: Simulator,
    policy: Policy,
    primitives: Mapping[PrimitiveKind, Primitive],
    meta: EpisodeMeta,
    metrics: Sequence[Metric] = (),
    reward: Reward | None = None,
    sink: EpisodeSink | None = None,
    episode_dir: Path | None = None,
    max_steps: int,
    dense: bool = False,
    success: Success | None = None,
    stop_on_divergence: bool = False,
) -> EpisodeResult:
    """Reset to ``meta.task``, then act, execute, measure and record up to ``max_steps`` times.

    A step after which ``success`` holds is ``terminated`` and ends the episode; the last step
    of an episode that never succeeds is ``truncated``.

    Args:
        sim: The simulator.
        policy: Chooses each action; reset with ``meta.seed``.
        primitives: Executor for each primitive kind the policy may choose.
        meta: The episode's task, seed and provenance (recorded with the episode).
        metrics: Measured on every state.
        reward: Scores each transition; its raw terms are recorded beside it.
        sink: Receives every step (and dense frames when ``dense``).
        episode_dir: Folder the sink writes into (default: the working directory).
        max_steps: Number of decisions.
        dense: Send the frames sampled during each primitive to the sink.
        success: The task's success condition (None: only the step limit ends an episode).
        stop_on_divergence: A :class:`garmentfw.errors.SimulationError` while a step executes
            ends the episode after its last whole step (``stopped: diverged: ...``) instead of
            propagating; the simulator is reset by the next episode.

    """
    started = time.perf_counter()
    with span("reset"):
        observation = sim.reset(meta.task)
        policy.reset(seed=meta.seed)
    initial = measure(metrics, meta.task, observation)
    step_metrics, rewards, kinds, reachable = [], [], [], []
    terminated = False
    stopped: str | None = None
    frames: list[Frame] = []

    def on_frame(frame: Frame) -> None:
        frames.append(frame)
        if sink is not None:
            with span("record"):
                sink.frame(frame)

    if sink is not None:
        with span("record"):
            sink.open(meta, episode_dir or Path.cwd())
    try:
        for index in range(max_steps):
            step_started = time.perf_counter()
            try:
                with span("decision"):
                    action = policy.act(observation)
            except StopEpisode as error:  # no valid action, or the policy's task is done
                stopped = str(error)
                break
            if action.kind not in primitives:
                known = ", ".join(str(k) for k in primitives) or "none"
                raise ConfigError(f"policy chose '{action.kind}' but the recipe's primitives are: "
                                  f"{known}; add one to the recipe's defaults (- primitive@primitives."
                                  f"{action.kind}: {action.kind})")
            frames.clear()
            outcome = take_step(sim=sim, primitive=primitives[action.kind], action=action,
                                task=meta.task, before=observation, metrics=metrics, reward=reward,
                                success=success, stop_on_divergence=stop_on_divergence,
                                on_frame=on_frame if dense else None)
            if outcome.diverged:
                stopped = outcome.diverged
                break
            after, terminated = outcome.after, outcome.terminated
            step = StepRecord(
                episode_id=meta.episode_id, index=index, before=observation, action=action,
                after=after, metrics=outcome.metrics, reward_terms=dict(outcome.terms),
                reward=outcome.reward, terminated=terminated,
                truncated=not terminated and index == max_steps - 1,
                reachable=outcome.reachable, info=outcome.info, frames=tuple(frames),
                wall_time_s=time.perf_counter() - step_started,
            )
            if sink is not None:
                with span("record"):
                    sink.write(step)
            step_metrics.append(outcome.metrics)
            rewards.append(outcome.reward)
            kinds.append(str(action.kind))
            reachable.append(step.reachable)
            observation = after
            if terminated:
                break
    finally:
        with span("record"):
            recording = sink.close() if sink is not None else None
    return EpisodeResult(
        meta=meta, initial_metrics=initial, step_metrics=tuple(step_metrics), rewards=tuple(rewards),
        primitives=tuple(kinds), wall_time_s=time.perf_counter() - started,
        recording=str(recording) if recording else None, terminated=terminated,
        reachable=tuple(reachable), stopped=stopped,
    )
