"""Fixtures of the learning tests: a short spatial-policy episode on the fake simulator."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from garmentfw.learning import Transition
from garmentfw.metrics import CoverageMetric, IoUMetric
from garmentfw.primitives import Fling, PickPlace
from garmentfw.rewards import CIKReward
from garmentfw.rollout import run_episode
from garmentfw.spatial import TransformSet, select_action, transform_set
from garmentfw.testing import FakeSimulator, FakeSimulatorConfig, FakeTaskSampler
from garmentfw.types import EpisodeMeta, Frame, Observation, PrimitiveAction, PrimitiveKind, StepRecord

IMAGE = 32


class RandomMapPolicy:
    """A spatial-action-map policy over random value maps: every action carries a choice."""

    def __init__(self, transforms: TransformSet) -> None:
        self.transforms = transforms

    def reset(self, *, seed: int) -> None:
        self._rng = np.random.default_rng(seed)

    def act(self, observation: Observation) -> PrimitiveAction:
        shape = (len(self.transforms), *self.transforms.image_size)
        values = {kind: self._rng.random(shape).astype(np.float32)
                  for kind in (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)}
        return select_action(self.transforms, observation, values)


class Collect:
    """An EpisodeSink keeping the steps."""

    def __init__(self) -> None:
        self.steps: list[StepRecord] = []

    def open(self, meta: EpisodeMeta, directory: Path) -> None:
        pass

    def frame(self, frame: Frame) -> None:
        pass

    def write(self, step: StepRecord) -> None:
        self.steps.append(step)

    def close(self) -> None:
        return None


@pytest.fixture(scope="session")
def steps() -> list[StepRecord]:
    """Three steps of a random-map policy with APS-Net's reward on a 32 px fake simulator."""
    sim = FakeSimulator(FakeSimulatorConfig(image_size=IMAGE, spacing_m=0.05))
    transforms = transform_set("standard", image_size=(IMAGE, IMAGE), rotations_deg=[0.0, 90.0],
                               scales=[1.0, 1.5])
    task = FakeTaskSampler().sample(np.random.default_rng(0))
    sink = Collect()
    run_episode(sim=sim, policy=RandomMapPolicy(transforms),
                primitives={PrimitiveKind.FLING: Fling(), PrimitiveKind.PICK_PLACE: PickPlace()},
                meta=EpisodeMeta(episode_id="learn-0000", task=task, seed=3),
                metrics=[CoverageMetric(), IoUMetric()], reward=CIKReward(), sink=sink, max_steps=3)
    return sink.steps


def _make_transition(index: int, *, size: int = 8, episode: str = "ep-0") -> Transition:
    """A small synthetic transition whose arrays encode ``index``."""
    rng = np.random.default_rng(index)
    return Transition(
        episode_id=episode, step_index=index,
        rgb=rng.integers(0, 256, (size, size, 3), dtype=np.uint8),
        depth=rng.random((size, size), dtype=np.float32) + 1.5,
        mask=rng.random((size, size)) > 0.5,
        kind=PrimitiveKind.FLING if index % 2 else PrimitiveKind.PICK_PLACE,
        transform_index=index % 5, pixel=(index % size, (3 * index) % size),
        reward=0.01 * index, reward_terms={"r_c": 0.5 + 0.01 * index, "delta_r_c": 0.01},
        terminated=index % 7 == 6, truncated=index % 7 == 5, reachable=index % 3 != 0,
    )


@pytest.fixture
def make_transition():
    """``make_transition(index, *, size=8, episode="ep-0")``: a synthetic transition."""
    return _make_transition
