"""Recorded episodes on the fake simulator, for tests of recording and export.

They run through the real episode loop (:func:`garmentfw.rollout.run_episode`) with the real
fling and pick-and-place primitives; only the policy is scripted (:class:`DemoPolicy`), so that
every recorded topic (dense frames, value maps, keypoints) has content.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np

import garmentfw
from garmentfw.camera import world_to_pixel
from garmentfw.core import EpisodeSink, Simulator
from garmentfw.metrics import CoverageMetric, IoUMetric
from garmentfw.primitives import Fling, PickPlace
from garmentfw.rewards import CoverageReward
from garmentfw.rollout import run_episode
from garmentfw.rollout.forwarding import ForwardingSink
from garmentfw.testing.fake_sim import FakeSimulator, FakeSimulatorConfig, FakeTaskSampler
from garmentfw.types import (
    EpisodeMeta,
    Observation,
    PrimitiveAction,
    PrimitiveKind,
    SpatialChoice,
    StepRecord,
    TaskSpec,
)

__all__ = ["DemoEpisode", "DemoPolicy", "demo_episode", "scripted_episode"]


@dataclass(frozen=True)
class DemoEpisode:
    """A finished demo episode: its metadata and every step as the sink received it."""

    meta: EpisodeMeta
    steps: tuple[StepRecord, ...]


class DemoPolicy:
    """Alternates a fling by the garment's two x-extreme points and a 10 cm pick-and-place.

    Not a policy to learn from: it exists so that recordings carry both primitives, action
    info and each form of :class:`~garmentfw.types.SpatialChoice`: flings one with a value map
    (drawn from the episode seed), the second step's pick-and-place one without, the fourth's
    none.
    """

    def reset(self, *, seed: int) -> None:
        """Start an episode."""
        self._rng = np.random.default_rng(seed)
        self._index = 0

    def act(self, observation: Observation) -> PrimitiveAction:
        """The next scripted action."""
        assert observation.state is not None
        index, self._index = self._index, self._index + 1
        points = observation.state.particle_positions
        camera = observation.camera
        value_map = self._rng.random(observation.mask.shape).astype(np.float32)
        if index % 2 == 0:
            picks = np.stack([points[np.argmin(points[:, 0])],
                              points[np.argmax(points[:, 0])]]).astype(np.float64)
            return PrimitiveAction(
                kind=PrimitiveKind.FLING, picks_world=picks, picks_pixel=world_to_pixel(camera, picks),
                arms=("left", "right"), info={"demo": True},
                choice=SpatialChoice(transform_index=index, rotation_rad=0.25 * index, scale=1.0,
                                     value=float(value_map.max()), value_map=value_map),
            )
        pick = points[np.argmax(points[:, 1])][None].astype(np.float64)
        place = pick + np.array([[0.0, 0.1, 0.0]])
        return PrimitiveAction(
            kind=PrimitiveKind.PICK_PLACE, picks_world=pick, places_world=place,
            picks_pixel=world_to_pixel(camera, pick), places_pixel=world_to_pixel(camera, place),
            arms=("right",),
            choice=None if index % 4 == 3 else SpatialChoice(
                transform_index=index, rotation_rad=0.0, scale=1.5, value=0.5),
        )


class _Collect(ForwardingSink):
    """An EpisodeSink that keeps every step and passes everything on to ``inner``."""

    def __init__(self, inner: EpisodeSink | None) -> None:
        super().__init__(inner)
        self.steps: list[StepRecord] = []

    def write(self, step: StepRecord) -> None:
        self.steps.append(step)
        super().write(step)


def scripted_episode(sim: Simulator, task: TaskSpec, *, steps: int = 4, seed: int = 0,
                     dense: bool = True, episode_id: str = "demo-0000",
                     sink: EpisodeSink | None = None, directory: Path | None = None) -> DemoEpisode:
    """Run ``steps`` :class:`DemoPolicy` actions on ``sim``, recording into ``sink`` as a run would.

    Metrics ``coverage`` and ``iou``, reward: the change of coverage.

    Args:
        sim: The simulator.
        task: The task to reset to.
        steps: Number of primitives.
        seed: Episode seed (value maps).
        dense: Record the frames sampled during each primitive.
        episode_id: Id of the episode.
        sink: Receives the episode (open, dense frames, steps, close) when given.
        directory: Folder the sink writes into (default: the working directory).

    """
    meta = EpisodeMeta(episode_id=episode_id, task=task, seed=seed,
                       config={"sim": {"name": type(sim).__name__}, "steps": steps},
                       versions={"garmentfw": garmentfw.__version__}, git_revision="0" * 40)
    collect = _Collect(sink)
    run_episode(sim=sim, policy=DemoPolicy(),
                primitives={PrimitiveKind.FLING: Fling(), PrimitiveKind.PICK_PLACE: PickPlace()},
                meta=meta, metrics=[CoverageMetric(), IoUMetric()], reward=CoverageReward(),
                sink=collect, episode_dir=directory, max_steps=steps, dense=dense)
    return DemoEpisode(meta=meta, steps=tuple(collect.steps))


def demo_episode(*, steps: int = 4, seed: int = 0, dense: bool = True, image_size: int = 128,
                 spacing_m: float = 0.025, episode_id: str = "demo-0000") -> DemoEpisode:
    """:func:`scripted_episode` on a fake simulator and fake task ``seed``.

    Args:
        steps: Number of primitives.
        seed: Task and episode seed.
        dense: Collect dense frames during each primitive.
        image_size: Observation width and height, pixels.
        spacing_m: Particle spacing of the fake cloth, metres.
        episode_id: Id of the episode.

    """
    sim = FakeSimulator(FakeSimulatorConfig(image_size=image_size, spacing_m=spacing_m))
    task = FakeTaskSampler().sample(np.random.default_rng(seed))
    return scripted_episode(cast(Simulator, sim), task, steps=steps, seed=seed, dense=dense,
                            episode_id=episode_id)
