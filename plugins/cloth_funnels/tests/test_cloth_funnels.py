"""Cloth Funnels on the fake simulator and a rendered-like shirt: conformance, network, learning."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from garmentfw_cloth_funnels import (
    ClothFunnelsConfig,
    ClothFunnelsLearner,
    ClothFunnelsPolicy,
    build_network,
)
from garmentfw_cloth_funnels.configuration import PRESETS

from garmentfw import registry
from garmentfw.config import build
from garmentfw.config.recipes import compose_recipe
from garmentfw.primitives import Fling, PickPlace
from garmentfw.registry import ComponentKind
from garmentfw.rewards import FunnelsReward
from garmentfw.spatial.demo import garment_observation
from garmentfw.testing import FakeSimulator, check_policy, check_training, fake_transitions
from garmentfw.types import GarmentCategory, GarmentSpec, Observation, PrimitiveKind, TaskSpec

TASK = TaskSpec(task_id="fake/0", seed=3, garment=GarmentSpec(GarmentCategory.TOWEL, "fake"))


@pytest.fixture(scope="module")
def shirt_obs() -> Observation:
    return garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))


def test_cloth_funnels_passes_the_policy_checks_and_is_registered(shirt_obs):
    for obs in (FakeSimulator().reset(TASK), shirt_obs):
        check_policy(ClothFunnelsPolicy, obs, seed=5)
    built = registry.build(ComponentKind.POLICY, "cloth_funnels", ClothFunnelsConfig())
    assert isinstance(built, ClothFunnelsPolicy)
    assert len(built.transforms) == 85  # linspace(-180, 180, 17) x 5 scales
    assert built.inputs.channels == 5  # masked RGB + 2 coordinates


def test_the_value_is_035_rigid_plus_065_deformable(shirt_obs):
    policy = ClothFunnelsPolicy()
    raw = policy.value_maps(shirt_obs)
    assert raw.shape == (85, 2, 2, 128, 128)
    combined = policy.combine(raw)
    expected = 0.35 * raw[:, 0, 0] + 0.65 * raw[:, 1, 0]
    assert torch.allclose(combined[PrimitiveKind.FLING], expected, atol=1e-6)
    assert set(combined) == {PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE}
    for name in PRESETS:
        out = build_network(ClothFunnelsConfig(preset=name))(torch.zeros(1, 5, 128, 128))
        assert out.shape == (1, 2, 2, 128, 128)


def test_each_encoder_regresses_its_distance_decrease():
    batch = fake_transitions(lambda: ClothFunnelsPolicy(ClothFunnelsConfig(explore=True)),
                             {PrimitiveKind.FLING: Fling(), PrimitiveKind.PICK_PLACE: PickPlace()},
                             FunnelsReward())
    learner = ClothFunnelsLearner()
    targets = learner.targets(batch).numpy()
    assert np.allclose(targets[:, 0], batch["term.rigid_before"] - batch["term.rigid"], atol=1e-6)
    assert np.allclose(targets[:, 1], batch["term.deformable_decrease"])
    assert np.abs(targets).max() > 0.0
    first = learner.update(batch)["loss"]
    for _ in range(40):
        last = learner.update(batch)
    assert last["loss"] < 0.1 * first and set(last) == {"loss", "loss_rigid", "loss_deformable"}


def test_cloth_funnels_trains_and_resumes_exactly(tmp_path):
    check_training(["+train=cloth_funnels_cpu"], tmp_path)


def test_the_shipped_cpu_checkpoint_loads_by_one_word(shirt_obs):
    policy = build(ComponentKind.POLICY, compose_recipe("config", ["policy=cloth_funnels_cpu"]).policy)
    assert isinstance(policy, ClothFunnelsPolicy)
    assert policy.env_steps >= 4500  # trained with APS-Net's cpu budget
    assert policy.act(shirt_obs).kind in {PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE}
