import dataclasses

import numpy as np
import pytest

from garmentfw.core import seeded_rng
from garmentfw.primitives import PickPlace
from garmentfw.testing import (
    ConformanceError,
    FakeSimulator,
    FakeTaskSampler,
    check_observation,
    check_policy,
    check_primitive,
    check_simulator,
)
from garmentfw.types import PrimitiveAction, PrimitiveKind, SpatialChoice


@pytest.fixture
def task():
    return FakeTaskSampler().sample(seeded_rng(0))


def test_fake_simulator_conforms(task):
    check_simulator(FakeSimulator, task)


def test_fake_primitive_conforms(task):
    points = FakeSimulator().reset(task).state.particle_positions
    action = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=points[:1],
                             places_world=points[:1] + [0.1, 0.0, 0.0])
    check_primitive(PickPlace(), FakeSimulator, task, action)


class _NoisySim(FakeSimulator):
    """Breaks determinism and returns NaN depth: two named checks must fail."""

    def observe(self):
        observation = super().observe()
        depth = observation.depth.copy()
        depth[0, 0] = np.nan
        rgb = np.random.default_rng().integers(0, 255, observation.rgb.shape, dtype=np.uint8)
        return dataclasses.replace(observation, depth=depth, rgb=rgb)


def test_broken_simulator_fails_named_checks(task):
    with pytest.raises(ConformanceError) as caught:
        check_simulator(_NoisySim, task)
    names = {f.check for f in caught.value.failures}
    assert {"observation", "seed_determinism"} <= names
    assert "depth has NaN" in str(caught.value)


def test_observation_check_rejects_wrong_dtypes(task):
    observation = FakeSimulator().reset(task)
    with pytest.raises(AssertionError, match="depth"):
        check_observation(dataclasses.replace(observation, depth=observation.depth.astype(np.float64)))
    with pytest.raises(AssertionError, match="mask"):
        check_observation(dataclasses.replace(observation, mask=observation.mask.astype(np.uint8)))


class _HalfMapPolicy:
    """Records a value map at half the observation's resolution: the action check must fail."""

    def reset(self, *, seed):
        self._seed = seed

    def act(self, observation):
        h, w = observation.mask.shape
        choice = SpatialChoice(transform_index=0, rotation_rad=0.0, scale=1.0, value=1.0,
                               value_map=np.ones((h // 2, w // 2), np.float32))
        return PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=np.zeros((2, 3)), choice=choice)


def test_policy_check_wants_the_value_map_in_the_observation_frame(task):
    observation = FakeSimulator().reset(task)
    with pytest.raises(ConformanceError, match="value map") as caught:
        check_policy(_HalfMapPolicy, observation)
    assert {f.check for f in caught.value.failures} == {"action_0", "action_1", "action_2"}
    with pytest.raises(ValueError, match="value_map must be"):
        SpatialChoice(transform_index=0, rotation_rad=0.0, scale=1.0, value_map=np.ones((2, 2, 1)))
