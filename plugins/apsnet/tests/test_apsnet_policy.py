"""APS-Net's policy on the fake simulator and a rendered-like shirt: conformance, decisions."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from garmentfw_apsnet import APSNetConfig, APSNetPolicy, build_network
from garmentfw_apsnet.configuration import PRESETS

from garmentfw import registry
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind
from garmentfw.spatial.demo import garment_observation
from garmentfw.testing import FakeSimulator, check_policy
from garmentfw.types import GarmentCategory, GarmentSpec, Observation, PrimitiveKind, TaskSpec

TASK = TaskSpec(task_id="fake/0", seed=3, garment=GarmentSpec(GarmentCategory.TOWEL, "fake"))


@pytest.fixture(scope="module")
def fake_obs() -> Observation:
    return FakeSimulator().reset(TASK)


@pytest.fixture(scope="module")
def shirt_obs() -> Observation:
    return garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))


def test_apsnet_passes_the_policy_checks_and_is_registered(fake_obs, shirt_obs):
    for obs in (fake_obs, shirt_obs):
        check_policy(APSNetPolicy, obs, seed=5)
    built = registry.build(ComponentKind.POLICY, "apsnet", APSNetConfig(explore=True))
    assert isinstance(built, APSNetPolicy)


def test_greedy_action_is_the_masked_argmax_of_the_weighted_maps(shirt_obs):
    policy = APSNetPolicy()
    action = policy.act(shirt_obs)
    raw = policy.value_maps(shirt_obs)
    assert raw.shape == (80, 3, 2, 128, 128)
    values = policy.combine(raw)
    masks = policy.masks(shirt_obs)
    best = {kind: float(torch.where(torch.from_numpy(masks.for_kind(kind)), values[kind],
                                    torch.tensor(-np.inf)).max()) for kind in values}
    chosen = max(best, key=lambda kind: best[kind])
    assert action.kind is chosen
    k, row, col = action.info["transformed_pixel"]
    assert masks.for_kind(action.kind)[k, row, col]
    assert action.choice is not None and action.choice.value == pytest.approx(best[chosen], abs=1e-5)
    assert action.info["explored"] is False and action.info["epsilon"] == 0.0


def test_an_action_that_changed_nothing_is_not_chosen_again(shirt_obs, fake_obs):
    policy = APSNetPolicy()
    policy.reset(seed=0)
    first = policy.act(shirt_obs)
    second = policy.act(shirt_obs)  # the same observation: the first action had no effect
    third = policy.act(shirt_obs)
    chosen = [tuple(a.info["transformed_pixel"]) for a in (first, second, third)]
    assert len(set(chosen)) == 3
    masks = policy.masks(shirt_obs).excluding(first.kind, chosen[0])
    assert not masks.for_kind(first.kind)[chosen[0]]
    assert policy.masks(shirt_obs).for_kind(first.kind)[chosen[0]]  # the policy's own are intact
    policy.act(fake_obs)  # a new observation forgets the tried actions
    assert tuple(policy.act(shirt_obs).info["transformed_pixel"]) == chosen[0]
    policy.reset(seed=0)
    assert tuple(policy.act(shirt_obs).info["transformed_pixel"]) == chosen[0]


def test_exploration_follows_the_half_life(shirt_obs):
    policy = APSNetPolicy(APSNetConfig(explore=True))
    policy.reset(seed=1)
    explored = [policy.act(shirt_obs).info["explored"] for _ in range(40)]
    assert all(explored)  # epsilon = 1 at the start
    policy.env_steps = 5000
    assert policy.epsilon() == pytest.approx(0.5)
    kinds = set()
    policy.env_steps = 10**7
    for _ in range(3):
        action = policy.act(shirt_obs)
        assert action.info["explored"] is False
        kinds.add(action.kind)
    assert kinds <= {PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE}


def test_the_weights_follow_the_ablations():
    assert APSNetConfig().encoder_weights() == pytest.approx((0.2, 0.4, 0.4))
    assert APSNetConfig(keypoint_reward=False).encoder_weights() == pytest.approx((1 / 3, 2 / 3, 0.0))
    assert APSNetConfig(iou_reward=False).encoder_weights() == pytest.approx((1 / 3, 0.0, 2 / 3))
    assert len(APSNetConfig(keypoint_reward=False).active_encoders()) == 2
    # a map weighted 0 stays in the network: trained weights evaluate without it
    no_kpr_at_decision = APSNetConfig(alpha=1 / 3, beta=2 / 3).active_encoders()
    assert [w for _, w in no_kpr_at_decision] == pytest.approx([1 / 3, 2 / 3, 0.0])
    with pytest.raises(ConfigError, match="alpha"):
        APSNetConfig(alpha=0.8, beta=0.4)
    with pytest.raises(ConfigError, match="preset"):
        APSNetConfig(preset="huge")


def test_network_shapes_and_seeded_initial_weights():
    for name in PRESETS:
        config = APSNetConfig(preset=name, coordinate_channels=True)
        net = build_network(config)
        out = net(torch.zeros(2, config.in_channels, 128, 128))
        assert out.shape == (2, 3, 2, 128, 128)
    a, b = build_network(APSNetConfig(init_seed=3)), build_network(APSNetConfig(init_seed=3))
    c = build_network(APSNetConfig(init_seed=4))
    first = next(iter(a.state_dict()))
    assert torch.equal(a.state_dict()[first], b.state_dict()[first])
    assert not torch.equal(a.state_dict()[first], c.state_dict()[first])


def test_encoders_are_independent_networks():
    # one grouped stack: changing the IoU encoder's weights (stem rows and encoder groups of
    # block 1) changes the IoU maps only
    net = build_network(APSNetConfig())
    x = torch.randn(1, 4, 128, 128)
    before = net(x)
    with torch.no_grad():
        for conv in [net.stem[0], *(layer[0] for layer in net.down)]:
            per = conv.weight.shape[0] // 3
            conv.weight[per: 2 * per] += 0.5
    after = net(x)
    assert torch.equal(before[:, 0], after[:, 0]) and torch.equal(before[:, 2], after[:, 2])
    assert not torch.equal(before[:, 1], after[:, 1])


def test_the_shipped_checkpoint_loads_by_name_and_a_wrong_name_says_what_is_shipped(shirt_obs):
    from garmentfw_apsnet.policy import SHIPPED, checkpoint_path

    assert checkpoint_path("cpu") == SHIPPED / "cpu"
    trained, fresh = APSNetPolicy(APSNetConfig(checkpoint="cpu")), APSNetPolicy()
    assert trained.env_steps == 4508
    name = next(iter(fresh.network.state_dict()))
    assert not torch.equal(trained.network.state_dict()[name], fresh.network.state_dict()[name])
    assert trained.act(shirt_obs).kind in (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
    APSNetPolicy(APSNetConfig(checkpoint="cpu", alpha=1 / 3, beta=0.0))  # w/o IoU, at decision time
    with pytest.raises(ConfigError, match=r"trained with policy\.keypoint_reward=True"):  # 3 encoders
        APSNetConfig(checkpoint="cpu", keypoint_reward=False)
    with pytest.raises(ConfigError, match="shipped: cpu"):
        checkpoint_path("no_such_checkpoint")


def test_apsnet_flings_over_the_standard_transform_set():
    from garmentfw.spatial import STANDARD, transform_set

    aps = transform_set("apsnet")
    assert aps.name == "apsnet" and (aps.rotations_rad, aps.scales) == (STANDARD.rotations_rad, STANDARD.scales)
    assert (aps.fling_half_width_px, aps.place_distance_px) == (STANDARD.fling_half_width_px,
                                                                STANDARD.place_distance_px)


def test_a_goal_channel_policy_decides_on_the_goal_and_learns_from_stored_goals(shirt_obs, fake_obs):
    from garmentfw_apsnet.learner import APSNetLearner

    from garmentfw.learning import Transition, stack_transitions
    from garmentfw.types import StepRecord

    config = APSNetConfig(target_channel=True, regress="after")
    assert config.in_channels == 5 and APSNetConfig().in_channels == 4
    policy = APSNetPolicy(config)
    assert policy.value_maps(shirt_obs).shape == (80, 3, 2, 128, 128)
    action = policy.act(shirt_obs)
    step = StepRecord(episode_id="goal-0", index=0, before=shirt_obs, action=action,
                      after=shirt_obs, metrics={}, reward=0.0,
                      reward_terms={"r_c": 0.5, "r_i": 0.4, "r_k": -0.3})
    batch = stack_transitions([Transition.from_step(step)] * 2)
    learner = APSNetLearner(config)
    assert learner.predictions(batch).shape == (2, 3)
    assert np.isfinite(learner.update(batch)["loss"])
