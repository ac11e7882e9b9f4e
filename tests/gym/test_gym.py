"""``garmentfw/Unfold-v0`` on the fake simulator: Gymnasium's own checker, determinism, info, vectors."""

from __future__ import annotations

import functools
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.error import ResetNeeded
from gymnasium.utils.env_checker import check_env

import garmentfw.gym
from garmentfw import registry
from garmentfw.config import build
from garmentfw.errors import ConfigError, SimulationError
from garmentfw.hooks import hookimpl, manager
from garmentfw.policies import RandomPolicy, RandomPolicyConfig
from garmentfw.registry import ComponentFactory, ComponentKind
from garmentfw.testing.fake_sim import FakeSimulator, FakeSimulatorConfig
from garmentfw.types import PrimitiveKind

ENV_ID = garmentfw.gym.ENV_ID
FAKE = {"sim": "fake", "task": "fake", "reward": "cik"}


def make(**overrides):
    return gymnasium.make(ENV_ID, **{**FAKE, **overrides})


def first(mask: np.ndarray, *, valid: bool) -> tuple[int, ...]:
    """The first (primitive, transform, row, col) that is (or is not) a valid action."""
    return tuple(int(i) for i in np.argwhere(mask if valid else ~mask)[0])


def as_action(index: tuple[int, ...]) -> dict:
    primitive, k, row, col = index
    return {"primitive": np.int64(primitive), "transform": np.int64(k),
            "pixel": np.array([row, col], np.int64)}


def same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(np.array_equal(a[key], b[key]) for key in a)


@pytest.mark.parametrize("privileged", [False, True])
def test_gymnasium_check_env_passes_without_a_warning(privileged):
    env = make(privileged=privileged, max_steps=4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a checker warning (bounds, dtypes, shared data) fails
        check_env(env.unwrapped)
    env.close()


def test_spaces_are_the_images_and_the_spatial_action_map():
    env = make(privileged=True).unwrapped
    obs_space, act_space = env.observation_space, env.action_space
    assert obs_space["rgb"].shape == (128, 128, 3) and obs_space["rgb"].dtype == np.uint8
    assert obs_space["depth"].shape == (128, 128) and obs_space["depth"].dtype == np.float32
    assert obs_space["mask"].shape == (128, 128) and obs_space["mask"].dtype == np.uint8
    assert obs_space["particles"].shape == (4096, 3)
    assert env.primitive_kinds == (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
    assert act_space["primitive"].n == 2
    assert act_space["transform"].n == 80  # standard: 16 rotations x 5 scales
    assert list(act_space["pixel"].nvec) == [128, 128]
    obs, info = env.reset(seed=0)
    state = env.observation.state
    count = len(state.particle_positions)
    assert count == 21 * 17 and obs["particle_count"] == count  # the fake's 0.5 x 0.4 m grid at 2.5 cm
    np.testing.assert_array_equal(obs["particles"][:count], state.particle_positions)
    assert not obs["particles"][count:].any()
    assert info["keypoint_names"] == ("bottom_left", "bottom_right", "top_left", "top_right")
    np.testing.assert_array_equal(obs["keypoints"][1], state.keypoints["bottom_right"])
    np.testing.assert_array_equal(obs["mask"], env.observation.mask.astype(np.uint8))
    assert 0 < obs["mask"].sum() < obs["mask"].size and obs["depth"].max() == pytest.approx(2.0)


def test_reset_with_a_seed_gives_the_same_task_and_observation():
    a, b = make().unwrapped, make().unwrapped
    obs_a, info_a = a.reset(seed=5)
    a.step(as_action(first(a.valid_actions(), valid=True)))  # a step in between changes nothing
    obs_a2, info_a2 = a.reset(seed=5)
    obs_b, info_b = b.reset(seed=5)
    assert info_a["task_id"] == info_a2["task_id"] == info_b["task_id"]
    assert same(obs_a, obs_b) and same(obs_a, obs_a2)
    assert info_a["metrics"] == info_b["metrics"]
    tasks = {a.reset(seed=seed)[1]["task_id"] for seed in range(6)}
    assert len(tasks) >= 3  # seeds draw different tasks of the fake's 10
    assert a.reset(options={"task_index": 3})[1]["task_id"] == "fake/0003"
    with pytest.raises(ConfigError, match=r"task_index = 10 is not a task"):
        a.reset(options={"task_index": 10})
    with pytest.raises(ConfigError, match=r"unknown reset option 'tsk'; known: task, task_index"):
        a.reset(options={"tsk": 1})


def test_a_step_reports_the_metrics_and_the_raw_reward_terms():
    env = make().unwrapped
    _, reset_info = env.reset(seed=1)
    before, task = env.observation, env.task
    _, reward, terminated, truncated, info = env.step(as_action(first(env.valid_actions(), valid=True)))
    after = env.observation
    assert after is not before and info["action_valid"] and info["executed"] and info["reachable"]
    expected = build(ComponentKind.METRIC, {"name": "unfold"})(task, after)
    assert set(info["metrics"]) == {"coverage", "iou", "kd", "kd_px", "kd_norm", "kd_sym", "kd_sym_norm",
                                    "coverage_particles", "particle_distance"}
    assert info["metrics"] == pytest.approx(dict(expected), abs=0)
    value, terms = build(ComponentKind.REWARD, {"name": "cik"})(task, before, after)
    assert info["reward_terms"] == pytest.approx(dict(terms), abs=0)
    assert reward == value == info["reward_terms"]["delta_r_cik"]
    assert info["reward_terms"]["r_c_before"] == reset_info["metrics"]["coverage"]
    assert info["step"] == 1 and not terminated and not truncated
    assert info["points_world"].shape == (2, 3) and info["points_pixel"].shape == (2, 2)


@pytest.mark.parametrize("fling_probability", [1.0, 0.0])
def test_actions_decode_as_the_spatial_policies_decode_their_choice(fling_probability):
    # a random valid action of the spatial action maps, chosen and decoded by the random
    # policy, then given to the env as (primitive, transform, pixel): the env must decode the
    # same world points and arms, and its primitive must leave the same state
    env = make().unwrapped
    env.reset(seed=2)
    policy = RandomPolicy(RandomPolicyConfig(fling_probability=fling_probability,
                                             fling_assignments="both"))
    policy.reset(seed=0)
    chosen = policy.act(env.observation)
    k, row, col = chosen.info["transformed_pixel"]
    action = {"primitive": np.int64(env.primitive_kinds.index(chosen.kind)), "transform": np.int64(k),
              "pixel": np.array([row, col], np.int64)}
    assert same(env.encode(chosen), action)
    task = env.task
    obs, _, _, _, info = env.step(action)
    points = [chosen.picks_world] + ([chosen.places_world] if chosen.places_world is not None else [])
    np.testing.assert_array_equal(info["points_world"], np.concatenate(points))
    assert info["arms"] == tuple(chosen.arms) and info["primitive"] == chosen.kind
    sim = FakeSimulator()
    sim.reset(task)
    result = build(ComponentKind.PRIMITIVE, {"name": str(chosen.kind)}).execute(sim, chosen)
    np.testing.assert_array_equal(obs["rgb"], result.observation.rgb)


def test_an_invalid_action_is_refused_with_the_penalty():
    env = make(invalid_penalty=0.25).unwrapped
    obs0, info0 = env.reset(seed=3)
    index = first(env.valid_actions(), valid=False)
    obs, reward, terminated, truncated, info = env.step(as_action(index))
    assert reward == -0.25
    assert (info["action_valid"], info["executed"], info["reachable"]) == (False, False, False)
    assert same(obs, obs0) and obs["rgb"] is not obs0["rgb"]
    assert info["metrics"] == info0["metrics"] and info["reward_terms"]["delta_r_cik"] == 0.0
    assert info["step"] == 1 and not terminated and not truncated


def test_an_invalid_action_runs_when_the_env_executes_them():
    env = make(invalid_action="execute", invalid_penalty=0.25).unwrapped
    env.reset(seed=3)
    # pick-and-place on a table pixel: executed; the grasp misses, so nothing moves
    index = first(env.valid_actions()[1:], valid=False)
    _, reward, _, _, info = env.step(as_action((1, *index[1:])))
    assert (info["action_valid"], info["executed"]) == (False, True)
    assert reward == pytest.approx(0.0, abs=1e-12)  # no penalty: the reward is the transition's


def test_success_terminates_and_the_step_limit_truncates():
    env = make(success={"metric": "coverage", "threshold": 0.0}).unwrapped
    env.reset(seed=0)
    _, _, terminated, truncated, info = env.step(as_action(first(env.valid_actions(), valid=True)))
    assert (terminated, truncated, info["is_success"]) == (True, False, True)
    with pytest.raises(ResetNeeded):
        env.step(as_action(first(env.valid_actions(), valid=True)))
    # kd is lower-is-better: kd <= 0 m is never reached, the step limit ends the episode
    env = make(success={"metric": "kd", "threshold": 0.0}, max_steps=2).unwrapped
    env.reset(seed=0)
    invalid = as_action(first(env.valid_actions(), valid=False))
    ends = [env.step(invalid)[2:4] for _ in range(2)]
    assert ends == [(False, False), (False, True)]


def test_no_valid_action_left_truncates_the_episode():
    env = make(sim={"name": "fake", "arm_reach_m": 0.01}).unwrapped  # the arms reach no pixel
    _, info = env.reset(seed=0)
    assert info["valid_action_count"] == 0
    _, _, terminated, truncated, info = env.step(as_action((0, 0, 0, 0)))
    assert (terminated, truncated, info["executed"]) == (False, True, False)
    assert info["stopped"].startswith("no valid action")


class DivergingFake(FakeSimulator):
    def move(self, targets_world, *, speed_m_s, on_frame=None):
        raise SimulationError("the cloth diverged (test simulator)")


class DivergingPlugin:
    @hookimpl
    def garmentfw_register_simulators(self) -> dict[str, ComponentFactory]:
        return {"diverging_fake": ComponentFactory(target=DivergingFake, config=FakeSimulatorConfig)}


def test_a_diverging_step_raises_or_stops_as_on_diverge_says():
    manager.plugin_manager().register(DivergingPlugin(), name="gfw_tests_gym")
    registry.reset()
    env = make(sim="diverging_fake").unwrapped
    env.reset(seed=0)
    with pytest.raises(SimulationError, match="diverged"):
        env.step(as_action(first(env.valid_actions(), valid=True)))
    env = make(sim="diverging_fake", on_diverge="stop").unwrapped
    obs0, _ = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(as_action(first(env.valid_actions(), valid=True)))
    assert (reward, terminated, truncated) == (0.0, False, True)
    assert info["stopped"] == "diverged: the cloth diverged (test simulator)" and same(obs, obs0)


def test_render_returns_a_copy_of_the_observation_image():
    env = make(render_mode="rgb_array")
    obs, _ = env.reset(seed=4)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (128, 128, 3)
    np.testing.assert_array_equal(frame, obs["rgb"])
    assert not np.shares_memory(frame, env.unwrapped.observation.rgb)


def test_async_vector_env_runs_two_copies():
    fn = functools.partial(gymnasium.make, f"garmentfw.gym:{ENV_ID}", **FAKE, max_steps=3)
    envs = gymnasium.vector.AsyncVectorEnv([fn, fn], context="spawn")
    try:
        obs, info = envs.reset(seed=[7, 8])
        assert obs["rgb"].shape == (2, 128, 128, 3) and obs["depth"].shape == (2, 128, 128)
        single = make(max_steps=3).unwrapped
        for i, seed in enumerate((7, 8)):
            alone, alone_info = single.reset(seed=seed)
            assert info["task_id"][i] == alone_info["task_id"]
            np.testing.assert_array_equal(obs["rgb"][i], alone["rgb"])
        envs.action_space.seed(0)
        truncations = []
        for _ in range(3):
            obs, rewards, _, truncated, info = envs.step(envs.action_space.sample())
            assert rewards.shape == (2,) and obs["mask"].shape == (2, 128, 128)
            assert info["metrics"]["coverage"].shape == (2,)
            coverage = info["metrics"]["coverage"]
            assert np.all((coverage > 0) & (coverage < 2))
            truncations.append(truncated.tolist())
        assert truncations[-1] == [True, True]  # max_steps = 3, no success on the fake
    finally:
        envs.close()


def _one_line(error: pytest.ExceptionInfo, text: str) -> None:
    message = str(error.value)
    assert "\n" not in message and text in message, message


@pytest.mark.parametrize(("overrides", "text"), [
    ({"sim": "no_such_sim"}, "unknown simulator 'no_such_sim'; known simulators: fake"),
    ({"task": {"name": "nope"}}, "unknown task sampler 'nope'"),
    ({"sim": {"name": "fake", "spacing": 0.02}}, "'spacing' is not a field of simulator 'fake' (at sim)"),
    ({"sim": {"name": "fake", "spacing_m": -1.0}}, "sim.spacing_m = -1.0 is out of range: must be > 0 m"),
    ({"max_step": 3}, f"'max_step' is not an argument of {ENV_ID}; its arguments: sim, task"),
    ({"max_steps": 0}, "env.max_steps = 0 is out of range: must be >= 1 steps"),
    ({"metrics": ["coverag"]}, "unknown metric 'coverag'"),
    ({"success": {"metric": "coverag"}}, "success.metric = 'coverag' is not measured"),
    ({"success": {"metrc": "coverage"}}, "'metrc' is not a field of env success"),
    ({"primitives": ["fold_step"]}, "fold_step primitive, which a spatial action map cannot choose"),
    ({"invalid_action": "ignore"}, "unknown invalid_action 'ignore'; use one of refuse, execute"),
    ({"transforms": "nope"}, "unknown transform set 'nope'"),
])
def test_bad_input_fails_in_one_line(overrides, text):
    with pytest.raises(ConfigError) as error:
        make(**overrides)
    _one_line(error, text)


def test_a_camera_of_another_size_is_refused_at_reset():
    env = make(sim={"name": "fake", "image_size": 64}).unwrapped
    with pytest.raises(ConfigError) as error:
        env.reset(seed=0)
    _one_line(error, "the simulator renders 64 x 64 images but the transform set works on 128 x 128")
