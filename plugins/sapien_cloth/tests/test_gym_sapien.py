"""``garmentfw/Unfold-v0`` on the SAPIEN simulator (real SAPIEN and the cloth solver).

Kept short: the stored towel tasks (the smallest shipped garment, about 700 particles) start
from their stored settled state, so a reset simulates no crumpling; most of Gymnasium's random
actions fall outside the action masks and are refused without simulating.
"""

from __future__ import annotations

import math
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import garmentfw.gym
from garmentfw.types import PrimitiveKind

pytestmark = pytest.mark.integration
TOWELS = {"name": "stored", "category": "towel"}


@pytest.fixture(scope="module")
def env():
    env = gymnasium.make(garmentfw.gym.ENV_ID, sim="sapien_cloth", task=TOWELS, reward="cik",
                         max_steps=3, privileged=True)
    yield env
    env.close()


def test_gymnasium_check_env_passes_on_sapien(env):
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)  # gymnasium's checker warns with UserWarning
        check_env(env.unwrapped)


def test_a_pick_and_place_moves_the_towel_and_is_measured(env):
    unwrapped = env.unwrapped
    obs, info = env.reset(seed=0)
    task = unwrapped.task
    assert obs["particle_count"] == len(task.initial_positions)
    assert 0.0 < info["metrics"]["coverage"] <= 1.0 and info["valid_action_count"] > 0
    # the identity transform (rotation 0, scale 1): its pixels are the observation's, and a
    # pick-and-place moves the pick 10 px (about 11 cm) along +x
    k = unwrapped.transforms.index(unwrapped.transforms.rotations_rad.index(0.0),
                                   unwrapped.transforms.scales.index(1.0))
    assert math.isclose(unwrapped.transforms.rotations[k], 0.0, abs_tol=1e-12)
    primitive = unwrapped.primitive_kinds.index(PrimitiveKind.PICK_PLACE)
    valid = np.argwhere(unwrapped.valid_actions()[primitive, k])
    centre = np.argwhere(obs["mask"]).mean(0)
    row, col = valid[np.argmin(np.linalg.norm(valid - centre, axis=1))]
    before = obs["particles"][: obs["particle_count"]]
    after_obs, reward, terminated, truncated, info = env.step(
        {"primitive": primitive, "transform": k, "pixel": np.array([row, col])})
    after = after_obs["particles"][: after_obs["particle_count"]]
    assert info["action_valid"] and info["executed"] and info["reachable"]
    pick, place = info["points_world"]
    assert place[0] - pick[0] > 0.09 and abs(place[1] - pick[1]) < 0.002  # 10 px along +x
    near = np.linalg.norm(before[:, :2] - pick[:2], axis=1) < 0.025  # the grasp's particles
    landed = np.linalg.norm(after[near, :2] - place[:2], axis=1)
    shift = np.median(after[near, 0] - before[near, 0])
    assert landed.min() < 0.015, landed.min()  # the grasped particle lands on the place point
    assert shift > 0.05, shift  # and its neighbours go most of the 11 cm with it
    assert {"coverage", "iou", "kd"} <= set(info["metrics"])
    assert reward == info["reward_terms"]["delta_r_cik"]
    assert not truncated and terminated == (info["metrics"]["coverage"] >= 0.95)
