"""The episode loop, in one place."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from garmentfw.core import EpisodeSink, Metric, Policy, Primitive, Reward, Simulator
from garmentfw.errors import ConfigError
from garmentfw.types import EpisodeMeta, Frame, Observation, PrimitiveKind, StepRecord, TaskSpec

__all__ = ["EpisodeResult", "measure", "run_episode"]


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


def measure(metrics: Sequence[Metric], task: TaskSpec, observation: Observation) -> dict[str, float]:
    """Every metric of one state, merged into one mapping."""
    values: dict[str, float] = {}
    for metric in metrics:
        values.update({k: float(v) for k, v in metric(task, observation).items()})
    return values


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
) -> EpisodeResult:
    """Reset to ``meta.task``, then act, execute, measure and record ``max_steps`` times.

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

    """
    started = time.perf_counter()
    observation = sim.reset(meta.task)
    policy.reset(seed=meta.seed)
    initial = measure(metrics, meta.task, observation)
    step_metrics, rewards, kinds = [], [], []
    frames: list[Frame] = []

    def on_frame(frame: Frame) -> None:
        frames.append(frame)
        if sink is not None:
            sink.frame(frame)

    if sink is not None:
        sink.open(meta, episode_dir or Path.cwd())
    try:
        for index in range(max_steps):
            step_started = time.perf_counter()
            action = policy.act(observation)
            if action.kind not in primitives:
                known = ", ".join(str(k) for k in primitives)
                raise ConfigError(f"policy chose '{action.kind}' but the recipe configures only: {known}")
            frames.clear()
            result = primitives[action.kind].execute(
                sim, action, on_frame=on_frame if dense else None
            )
            after = result.observation
            values = measure(metrics, meta.task, after)
            value, terms = reward(meta.task, observation, after) if reward else (0.0, {})
            step = StepRecord(
                episode_id=meta.episode_id, index=index, before=observation, action=action,
                after=after, metrics=values, reward_terms=dict(terms), reward=float(value),
                done=index == max_steps - 1, frames=tuple(frames),
                wall_time_s=time.perf_counter() - step_started,
            )
            if sink is not None:
                sink.write(step)
            step_metrics.append(values)
            rewards.append(float(value))
            kinds.append(str(action.kind))
            observation = after
    finally:
        recording = sink.close() if sink is not None else None
    return EpisodeResult(
        meta=meta, initial_metrics=initial, step_metrics=tuple(step_metrics), rewards=tuple(rewards),
        primitives=tuple(kinds), wall_time_s=time.perf_counter() - started,
        recording=str(recording) if recording else None,
    )
