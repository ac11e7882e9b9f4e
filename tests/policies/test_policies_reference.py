import numpy as np
import pytest

from garmentfw import registry
from garmentfw.camera import world_to_pixel
from garmentfw.metrics import UnfoldMetrics
from garmentfw.policies import (
    PolicyInputError,
    RandomPolicy,
    RandomPolicyConfig,
    ScriptedPolicy,
    ScriptedPolicyConfig,
    fling_pair,
)
from garmentfw.registry import ComponentKind
from garmentfw.rewards import CIKReward
from garmentfw.spatial.demo import garment_observation
from garmentfw.testing import FakeSimulator, check_policy
from garmentfw.types import (
    EpisodeMeta,
    GarmentCategory,
    GarmentSpec,
    Observation,
    PrimitiveKind,
    TaskSpec,
)

TASK = TaskSpec(task_id="fake/0", seed=3, garment=GarmentSpec(GarmentCategory.TOWEL, "fake"))


@pytest.fixture(scope="module")
def fake_obs() -> Observation:
    return FakeSimulator().reset(TASK)


@pytest.fixture(scope="module")
def shirt_obs() -> Observation:
    return garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))


def test_policies_pass_the_conformance_check(fake_obs, shirt_obs):
    for obs in (fake_obs, shirt_obs):
        check_policy(RandomPolicy, obs, seed=5)
        check_policy(ScriptedPolicy, obs, seed=5)
    assert {"random", "scripted"} <= set(registry.components(ComponentKind.POLICY))
    built = registry.build(
        ComponentKind.POLICY, "random", RandomPolicyConfig(fling_probability=1.0)
    )
    assert isinstance(built, RandomPolicy)


def test_random_actions_are_valid_masked_actions(shirt_obs):
    policy = RandomPolicy(RandomPolicyConfig(fling_probability=0.3))
    policy.reset(seed=11)
    masks = policy.masks(shirt_obs)
    kinds = []
    for _ in range(200):
        action = policy.act(shirt_obs)
        k, row, col = action.info["transformed_pixel"]
        assert masks.for_kind(action.kind)[k, row, col]
        kinds.append(action.kind)
        if action.kind is PrimitiveKind.FLING:
            assert abs(action.choice.rotation_rad) <= np.pi / 2 + 1e-9
            assert shirt_obs.mask[tuple(np.floor(action.picks_pixel + 0.5).astype(int).T)].all()
        else:
            assert shirt_obs.mask[tuple(np.floor(action.picks_pixel[0] + 0.5).astype(int))]
    share = np.mean([k is PrimitiveKind.FLING for k in kinds])
    assert 0.2 < share < 0.4  # binomial(200, 0.3): std 0.032


def test_random_primitive_probability_extremes_and_seeds(shirt_obs):
    for p, kind in ((1.0, PrimitiveKind.FLING), (0.0, PrimitiveKind.PICK_PLACE)):
        policy = RandomPolicy(RandomPolicyConfig(fling_probability=p))
        policy.reset(seed=0)
        assert all(policy.act(shirt_obs).kind is kind for _ in range(20))
    a, b = RandomPolicy(), RandomPolicy()
    a.reset(seed=1)
    b.reset(seed=2)
    assert any(
        not np.array_equal(a.act(shirt_obs).picks_world, b.act(shirt_obs).picks_world)
        for _ in range(5)
    )


def test_scripted_flings_at_the_shoulders_then_places_the_worst_keypoint(shirt_obs):
    policy = ScriptedPolicy()
    policy.reset(seed=0)
    fling = policy.act(shirt_obs)
    keys = shirt_obs.state.keypoints
    assert fling.kind is PrimitiveKind.FLING and fling.arms == ("left", "right")
    assert sorted(fling.info["keypoints"]) == ["left_shoulder", "right_shoulder"]
    assert fling.picks_world[0, 0] < fling.picks_world[1, 0]
    shoulders = np.stack([keys["left_shoulder"], keys["right_shoulder"]])
    if shoulders[0, 0] > shoulders[1, 0]:
        shoulders = shoulders[::-1]
    np.testing.assert_allclose(fling.picks_world, shoulders, atol=1e-12)
    place = policy.act(shirt_obs)
    target = shirt_obs.target.keypoints_world
    errors = {n: np.linalg.norm(keys[n] - target[n]) for n in keys}
    worst = max(errors, key=errors.get)
    assert place.kind is PrimitiveKind.PICK_PLACE and place.info["keypoint"] == worst
    np.testing.assert_allclose(place.picks_world[0], keys[worst], atol=1e-6)
    np.testing.assert_allclose(place.places_world[0], target[worst], atol=1e-6)
    np.testing.assert_allclose(
        place.places_pixel, world_to_pixel(shirt_obs.camera, place.places_world)
    )


def test_scripted_fallbacks_and_refling(fake_obs, shirt_obs):
    keys = fake_obs.state.keypoints
    assert fling_pair(keys, ("left_shoulder", "right_shoulder")) == ("top_left", "top_right")
    assert set(
        fling_pair({"a": np.zeros(3), "b": np.ones(3), "c": np.full(3, 0.1)}, ("x", "y"))
    ) == {"a", "b"}
    policy = ScriptedPolicy(
        ScriptedPolicyConfig(flings=1, refling_below_coverage=1.5, max_flings=2)
    )
    policy.reset(seed=0)
    kinds = [policy.act(shirt_obs).kind for _ in range(4)]
    assert kinds == [
        PrimitiveKind.FLING,
        PrimitiveKind.FLING,
        PrimitiveKind.PICK_PLACE,
        PrimitiveKind.PICK_PLACE,
    ]
    bare = Observation(
        rgb=fake_obs.rgb, depth=fake_obs.depth, mask=fake_obs.mask, camera=fake_obs.camera
    )
    with pytest.raises(PolicyInputError, match="privileged"):
        policy.act(bare)


def test_scripted_episode_on_the_fake_simulator_improves_the_reward():
    from garmentfw.rollout import run_episode

    primitives = {
        PrimitiveKind.FLING: registry.build(ComponentKind.PRIMITIVE, "fling"),
        PrimitiveKind.PICK_PLACE: registry.build(ComponentKind.PRIMITIVE, "pick_place"),
    }
    result = run_episode(
        sim=FakeSimulator(),
        policy=ScriptedPolicy(),
        primitives=primitives,
        meta=EpisodeMeta(episode_id="e0", task=TASK, seed=0),
        metrics=[UnfoldMetrics()],
        reward=CIKReward(),
        max_steps=3,
    )
    assert result.primitives == ("fling", "pick_place", "pick_place")
    assert result.step_metrics[-1]["kd"] < result.initial_metrics["kd"]
    assert sum(result.rewards) > 0


def test_scripted_reads_the_reach_disc_when_the_simulator_gives_no_reach_maps():
    import dataclasses

    from garmentfw.types import ArmBase

    observation = FakeSimulator().reset(_fake_task())
    assert not observation.reach_maps
    near = np.array([[-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]])
    policy = ScriptedPolicy()
    assert not policy._out_of_reach(observation, near, ("left", "right"))
    short = tuple(ArmBase(a.name, a.position_m, a.yaw_rad, 0.5) for a in observation.arms)
    assert policy._out_of_reach(dataclasses.replace(observation, arms=short), near, ("left", "right"))


def _fake_task():
    from garmentfw.testing import FakeTaskSampler

    return FakeTaskSampler()[0]
