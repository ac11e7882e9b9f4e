"""FlingBot on the fake simulator and a rendered-like shirt: conformance, network, learning."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from garmentfw_flingbot import FlingBotConfig, FlingBotLearner, FlingBotPolicy, build_network
from garmentfw_flingbot.configuration import PRESETS

from garmentfw import registry
from garmentfw.config import build
from garmentfw.config.recipes import compose_recipe
from garmentfw.errors import ConfigError
from garmentfw.primitives import Fling
from garmentfw.registry import ComponentKind
from garmentfw.rewards import CoverageReward
from garmentfw.spatial.demo import garment_observation
from garmentfw.testing import FakeSimulator, check_policy, check_training, fake_transitions
from garmentfw.types import GarmentCategory, GarmentSpec, Observation, PrimitiveKind, TaskSpec

TASK = TaskSpec(task_id="fake/0", seed=3, garment=GarmentSpec(GarmentCategory.TOWEL, "fake"))


@pytest.fixture(scope="module")
def shirt_obs() -> Observation:
    return garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))


def test_flingbot_passes_the_policy_checks_flings_only_and_is_registered(shirt_obs):
    for obs in (FakeSimulator().reset(TASK), shirt_obs):
        check_policy(FlingBotPolicy, obs, seed=5)
    explorer = FlingBotPolicy(FlingBotConfig(explore=True))
    explorer.reset(seed=0)
    kinds = {explorer.act(shirt_obs).kind for _ in range(6)} | {FlingBotPolicy().act(shirt_obs).kind}
    assert kinds == {PrimitiveKind.FLING}
    built = registry.build(ComponentKind.POLICY, "flingbot", FlingBotConfig())
    assert isinstance(built, FlingBotPolicy)
    assert len(built.transforms) == 85  # 17 rotations over [-90, 90] deg x 5 scales
    with pytest.raises(ConfigError, match="flings only"):
        FlingBotConfig(primitives=("fling", "pick_place"))


def test_network_shapes_and_seeded_initial_weights():
    for name in PRESETS:
        out = build_network(FlingBotConfig(preset=name))(torch.zeros(2, 4, 128, 128))
        assert out.shape == (2, 1, 1, 128, 128)
    a, b = build_network(FlingBotConfig(init_seed=3)), build_network(FlingBotConfig(init_seed=3))
    first = next(iter(a.state_dict()))
    assert torch.equal(a.state_dict()[first], b.state_dict()[first])
    assert not torch.equal(a.state_dict()[first], build_network(FlingBotConfig()).state_dict()[first])


def test_the_learner_regresses_the_change_of_coverage():
    batch = fake_transitions(lambda: FlingBotPolicy(FlingBotConfig(explore=True)),
                             {PrimitiveKind.FLING: Fling()}, CoverageReward())
    learner = FlingBotLearner()
    assert np.allclose(learner.targets(batch).numpy()[:, 0], batch["term.delta_coverage"])
    first = learner.update(batch)["loss"]
    for _ in range(40):
        last = learner.update(batch)
    assert last["loss"] < 0.1 * first and set(last) == {"loss"}


def test_the_learner_can_regress_another_reward_term_and_says_when_it_is_missing():
    from garmentfw.rewards import CIKReward

    batch = fake_transitions(lambda: FlingBotPolicy(FlingBotConfig(explore=True)),
                             {PrimitiveKind.FLING: Fling()}, CIKReward())
    learner = FlingBotLearner(FlingBotConfig(reward_term="delta_r_cik"))
    assert np.allclose(learner.targets(batch).numpy()[:, 0], batch["term.delta_r_cik"])
    assert set(learner.head_targets(batch)) == {"delta_r_cik"}
    with pytest.raises(ConfigError, match=r"regresses \['delta_coverage'\].*reward=cik"):
        FlingBotLearner().targets(batch)


def test_flingbot_trains_and_resumes_exactly(tmp_path):
    check_training(["+train=flingbot_cpu"], tmp_path)


def test_the_shipped_cpu_checkpoint_loads_by_one_word(shirt_obs):
    policy = build(ComponentKind.POLICY, compose_recipe("config", ["policy=flingbot_cpu"]).policy)
    assert isinstance(policy, FlingBotPolicy)
    assert policy.env_steps >= 4500  # trained with APS-Net's cpu budget
    assert policy.act(shirt_obs).kind is PrimitiveKind.FLING
