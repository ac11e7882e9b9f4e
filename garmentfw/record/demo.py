"""A scripted demo episode on the fake simulator, for tests, the benchmark and the docs.

Not a policy: it alternates a two-arm fling-like motion and a pick-and-place at the garment's
extreme points, so every recorded topic (dense frames, value maps, keypoints) has content.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np

import garmentfw
from garmentfw.camera import world_to_pixel
from garmentfw.core import EpisodeSink, Simulator
from garmentfw.testing.fake_sim import FakeSimulator, FakeSimulatorConfig, FakeTaskSampler
from garmentfw.types import (
    EpisodeMeta,
    Frame,
    Observation,
    PrimitiveAction,
    PrimitiveKind,
    StepRecord,
    TaskSpec,
)

__all__ = ["DemoEpisode", "demo_episode", "scripted_episode"]


@dataclass(frozen=True)
class DemoEpisode:
    """A finished demo episode and the frames its primitives produced."""

    meta: EpisodeMeta
    steps: tuple[StepRecord, ...]


def _coverage(obs: Observation) -> float:
    flat = int(obs.target.mask.sum()) if obs.target is not None else obs.mask.size
    return float(obs.mask.sum() / max(flat, 1))


def _action(obs: Observation, index: int, rng: np.random.Generator) -> PrimitiveAction:
    assert obs.state is not None
    points = obs.state.particle_positions
    left, right = points[np.argmin(points[:, 0])], points[np.argmax(points[:, 0])]
    value_map = rng.random(obs.mask.shape).astype(np.float32)
    if index % 2 == 0:
        picks = np.stack([left, right]).astype(np.float64)
        return PrimitiveAction(
            kind=PrimitiveKind.FLING, picks_world=picks, picks_pixel=world_to_pixel(obs.camera, picks),
            arms=("left", "right"), rotation_rad=0.25 * index, scale=1.0, transform_index=index,
            value=float(value_map.max()), value_map=value_map, info={"demo": True},
        )
    pick = points[np.argmax(points[:, 1])][None].astype(np.float64)
    place = pick + np.array([[0.0, 0.1, 0.0]])
    return PrimitiveAction(
        kind=PrimitiveKind.PICK_PLACE, picks_world=pick, places_world=place,
        picks_pixel=world_to_pixel(obs.camera, pick), places_pixel=world_to_pixel(obs.camera, place),
        arms=("right",), rotation_rad=0.0, scale=1.5, value=0.5,
    )


def _execute(sim: Simulator, action: PrimitiveAction, frames: list[Frame], dense: bool,
             sink: EpisodeSink | None) -> None:
    def record(frame: Frame) -> None:
        frames.append(frame)
        if sink is not None:
            sink.frame(frame)

    on_frame = record if dense else None
    arms = action.arms
    sim.grasp(dict(zip(arms, action.picks_world, strict=True)))
    if action.kind == PrimitiveKind.FLING:
        lift = {arm: np.array([-0.3 if arm == "left" else 0.3, 0.0, 0.5]) for arm in arms}
        sim.move(lift, speed_m_s=0.6, on_frame=on_frame)
        swing = {arm: p + np.array([0.0, 0.3, -0.45]) for arm, p in lift.items()}
        sim.move(swing, speed_m_s=1.2, on_frame=on_frame)
    else:
        assert action.places_world is not None
        up = {arm: p + np.array([0.0, 0.0, 0.1]) for arm, p in zip(arms, action.picks_world,
                                                                      strict=True)}
        sim.move(up, speed_m_s=0.4, on_frame=on_frame)
        sim.move(dict(zip(arms, action.places_world, strict=True)), speed_m_s=0.4, on_frame=on_frame)
    sim.release()
    sim.settle(max_time_s=0.5, on_frame=on_frame)


def scripted_episode(sim: Simulator, task: TaskSpec, *, steps: int = 4, seed: int = 0,
                     dense: bool = True, episode_id: str = "demo-0000",
                     sink: EpisodeSink | None = None, directory: Path | None = None) -> DemoEpisode:
    """Run ``steps`` scripted primitives on any simulator, recording into ``sink`` as a run would.

    Args:
        sim: The simulator.
        task: The task to reset to.
        steps: Number of primitives.
        seed: Value-map seed.
        dense: Collect dense frames during each primitive.
        episode_id: Id of the episode.
        sink: Receives the episode (open, dense frames, steps, close) when given.
        directory: Folder the sink writes into.

    """
    rng = np.random.default_rng(seed)
    meta = EpisodeMeta(episode_id=episode_id, task=task, seed=seed,
                       config={"sim": {"name": type(sim).__name__}, "steps": steps},
                       versions={"garmentfw": garmentfw.__version__}, git_revision="0" * 40)
    observation = sim.reset(task)
    if sink is not None:
        sink.open(meta, directory or Path.cwd())
    records = []
    for index in range(steps):
        started = time.perf_counter()
        action = _action(observation, index, rng)
        frames: list[Frame] = []
        _execute(sim, action, frames, dense, sink)
        after = sim.observe()
        coverage = _coverage(after)
        delta = coverage - _coverage(observation)
        step = StepRecord(
            episode_id=episode_id, index=index, before=observation, action=action, after=after,
            metrics={"coverage": coverage, "iou": 0.5 * coverage}, reward_terms={"r_c": delta},
            reward=delta, truncated=index == steps - 1, frames=tuple(frames),
            wall_time_s=time.perf_counter() - started,
        )
        if sink is not None:
            sink.write(step)
        records.append(step)
        observation = after
    if sink is not None:
        sink.close()
    return DemoEpisode(meta=meta, steps=tuple(records))


def demo_episode(*, steps: int = 4, seed: int = 0, dense: bool = True, image_size: int = 128,
                 spacing_m: float = 0.025, episode_id: str = "demo-0000") -> DemoEpisode:
    """Run ``steps`` scripted primitives on the fake simulator and return the records.

    Args:
        steps: Number of primitives.
        seed: Task and value-map seed.
        dense: Collect dense frames during each primitive (every 0.1 s of simulated time).
        image_size: Observation width and height, pixels.
        spacing_m: Particle spacing of the fake cloth, metres.
        episode_id: Id of the episode.

    """
    sim = FakeSimulator(FakeSimulatorConfig(image_size=image_size, spacing_m=spacing_m))
    task = FakeTaskSampler().sample(np.random.default_rng(seed))
    return scripted_episode(cast(Simulator, sim), task, steps=steps, seed=seed, dense=dense, episode_id=episode_id)
