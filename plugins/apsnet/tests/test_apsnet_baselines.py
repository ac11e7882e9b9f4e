"""The paper's p&p and S-fling baselines: APS-Net with one primitive, as one-word recipes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from garmentfw.config import build
from garmentfw.config.recipes import compose_recipe
from garmentfw.registry import ComponentKind
from garmentfw.spatial.demo import garment_observation
from garmentfw.testing import check_policy, check_training
from garmentfw.types import PrimitiveKind


@pytest.mark.parametrize(("name", "only"), [("pp", PrimitiveKind.PICK_PLACE),
                                            ("sfling", PrimitiveKind.FLING)])
def test_a_baseline_chooses_its_one_primitive_and_trains(name, only, tmp_path):
    shirt = garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))
    node = compose_recipe("config", [f"policy={name}"]).policy
    assert node.name == "apsnet"

    def make():
        return build(ComponentKind.POLICY, node)

    check_policy(make, shirt, seed=3)
    explorer = build(ComponentKind.POLICY, {**node, "explore": True})
    explorer.reset(seed=0)
    assert {explorer.act(shirt).kind for _ in range(6)} | {make().act(shirt).kind} == {only}
    check_training([f"+train={name}_cpu"], tmp_path, env_steps=30)


@pytest.mark.parametrize(("name", "only"), [("pp_cpu", PrimitiveKind.PICK_PLACE),
                                            ("sfling_cpu", PrimitiveKind.FLING)])
def test_a_shipped_baseline_checkpoint_loads_by_one_word(name, only):
    shirt = garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))
    policy = build(ComponentKind.POLICY, compose_recipe("config", [f"policy={name}"]).policy)
    assert policy.env_steps >= 4500  # trained with APS-Net's cpu budget
    assert policy.act(shirt).kind is only


def test_the_shipped_goal_channel_checkpoint_loads_by_one_word_and_sees_the_goal():
    shirt = garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))
    node = compose_recipe("config", ["policy=apsnet_goal_cpu"]).policy
    assert node.target_channel and str(node.calibrate_heads).lower() == "explained"
    policy = build(ComponentKind.POLICY, node)
    assert policy.env_steps >= 4500
    action = policy.act(shirt)
    assert action.kind in (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
    # the goal is an input: moving it changes the maps the decision is made on
    moved = dataclasses.replace(shirt, target=dataclasses.replace(
        shirt.target, mask=np.roll(shirt.target.mask, 12, axis=1)))
    assert not np.allclose(policy.act(moved).choice.value_map, action.choice.value_map)
