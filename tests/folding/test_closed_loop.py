"""Closed-loop folding: each step from the keypoints found before it, checked against the garment."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from garmentfw.core import StepwiseFolder
from garmentfw.errors import StopEpisode
from garmentfw.folding import HeuristicFolder
from garmentfw.folding.checks import implausible
from garmentfw.policies.config import UnfoldThenFoldConfig
from garmentfw.policies.unfold_fold import UnfoldThenFold
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import GarmentCategory

LS, PANTS = GarmentCategory.LONG_SLEEVE, GarmentCategory.PANTS


@pytest.fixture(scope="module")
def shirt():
    return garment_observation("long_sleeve")


def _keypoints(observation):
    return {k: np.asarray(v, np.float64) for k, v in observation.state.keypoints.items()}


@pytest.mark.parametrize("category", [LS, PANTS])
def test_step_by_step_on_unmoved_keypoints_is_the_whole_plan(category):
    observation = garment_observation(category.value)
    folder, keypoints = HeuristicFolder(), _keypoints(observation)
    assert isinstance(folder, StepwiseFolder)
    whole = folder.plan(observation, keypoints, category)
    first = folder.plan_step(observation, keypoints, category, ())
    second = folder.plan_step(observation, keypoints, category, (first,))
    for a, b in zip((first, second), whole, strict=True):
        np.testing.assert_allclose(a.picks_world, b.picks_world)
        np.testing.assert_allclose(a.places_world, b.places_world)
        assert a.info == b.info and a.arms == b.arms
    assert folder.plan_step(observation, keypoints, category, (first, second)) is None


def test_the_pants_second_fold_keeps_the_first_folds_line():
    observation = garment_observation("pants")
    folder, keypoints = HeuristicFolder(), _keypoints(observation)
    first = folder.plan_step(observation, keypoints, PANTS, ())
    folded = {**keypoints, "left_waist": keypoints["right_waist"], "left_bottom": keypoints["right_bottom"]}
    second = folder.plan_step(observation, folded, PANTS, (first,))
    middle = 0.5 * (keypoints["left_waist"] + keypoints["right_waist"])
    np.testing.assert_allclose(second.picks_world, [middle, keypoints["right_waist"]])


def test_keypoints_off_the_garment_or_with_swapped_sides_are_implausible(shirt):
    target = shirt.target.keypoints_world
    names = ("left_shoulder", "right_shoulder", "left_bottom", "right_bottom")
    assert implausible(_keypoints(shirt), target, names) is None
    far = {**_keypoints(shirt), "left_bottom": _keypoints(shirt)["left_bottom"] + [0.0, -0.4, 0.0]}
    assert "left_shoulder to left_bottom" in implausible(far, target, names)
    kp = _keypoints(shirt)
    swapped = {**kp, "left_bottom": kp["right_bottom"], "right_bottom": kp["left_bottom"]}
    # the swap keeps every bottom-to-bottom length; the shoulder-to-bottom ones change, so
    # check the order alone with a loose length tolerance
    assert "opposite orders" in implausible(swapped, target, names, tolerance=10.0)


def _policy(**fields):
    return UnfoldThenFold(UnfoldThenFoldConfig(unfold={"name": "random"}, category="long_sleeve",
                                               coverage_threshold=0.5, **fields))


def test_the_policy_reads_the_keypoints_again_before_every_step(shirt):
    policy = _policy()
    policy.reset(seed=0)
    first = policy.act(shirt)
    assert first.info["phase"] == "fold" and first.info["step"] == "sleeves_in"
    state = shirt.state
    moved = {**state.keypoints, "left_bottom": np.asarray(state.keypoints["left_bottom"]) + [0.0, 0.02, 0.0]}
    later = dataclasses.replace(shirt, state=dataclasses.replace(state, keypoints=moved))
    second = policy.act(later)  # planned from the keypoints as they are now
    np.testing.assert_allclose(second.picks_world[0], moved["left_bottom"])
    with pytest.raises(StopEpisode, match="folded: every fold step"):
        policy.act(later)


def test_an_implausible_layout_ends_the_episode_unfolded(shirt):
    policy = _policy()
    policy.reset(seed=0)
    state = shirt.state
    wrong = {**state.keypoints, "right_bottom": np.asarray(state.keypoints["right_shoulder"]) + [0.3, 0.0, 0.0]}
    with pytest.raises(StopEpisode, match="not folded: before fold step 1: implausible keypoints"):
        policy.act(dataclasses.replace(shirt, state=dataclasses.replace(state, keypoints=wrong)))
    open_loop = _policy(closed_loop=False)  # the open loop checks nothing and plans once
    open_loop.reset(seed=0)
    assert open_loop.act(dataclasses.replace(shirt, state=dataclasses.replace(state, keypoints=wrong))).info["step"] == "sleeves_in"
