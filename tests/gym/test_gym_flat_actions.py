"""FlatActions: the Dict action as one Discrete or MultiDiscrete action (for SB3-style learners)."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

from garmentfw.gym import ENV_ID, FlatActions


@pytest.fixture
def env():
    env = gymnasium.make(ENV_ID, sim="fake", task="fake", reward="cik", max_steps=5)
    yield env
    env.close()


def test_a_flat_index_is_the_dict_action_in_c_order(env):
    flat = FlatActions(env)
    assert flat.shape == (2, 80, 128, 128) and flat.action_space.n == 2 * 80 * 128 * 128
    flat.reset(seed=0)
    valid = env.unwrapped.valid_actions()
    p, k, row, col = (int(i) for i in np.argwhere(valid)[100])
    index = ((p * 80 + k) * 128 + row) * 128 + col
    action = flat.action(index)
    assert (action["primitive"], action["transform"], action["pixel"].tolist()) == (p, k, [row, col])
    mask = flat.action_masks()
    assert mask.shape == (flat.action_space.n,) and mask[index] and int(mask.sum()) == int(valid.sum())
    _, _, _, _, info = flat.step(index)
    assert info["action_valid"] and info["executed"]
    _, _, _, _, info = flat.step(int(np.flatnonzero(~flat.action_masks())[0]))
    assert not info["action_valid"] and not info["executed"]


def test_the_factorised_action_has_one_mask_per_axis(env):
    flat = FlatActions(env, factorised=True)
    assert flat.action_space.nvec.tolist() == [2, 80, 128, 128]
    flat.reset(seed=0)
    valid = env.unwrapped.valid_actions()
    mask = flat.action_masks()
    assert mask.shape == (2 + 80 + 128 + 128,)
    rows = valid.any(axis=(0, 1, 3))
    np.testing.assert_array_equal(mask[2 + 80:2 + 80 + 128], rows)
    assert 0 < rows.sum() < 128  # the garment covers some rows of the transformed images only
    p, k, row, col = (int(i) for i in np.argwhere(valid)[0])
    _, _, _, _, info = flat.step(np.array([p, k, row, col]))
    assert info["action_valid"] and info["step"] == 1
