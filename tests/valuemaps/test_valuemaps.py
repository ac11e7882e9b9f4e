"""The value-map machinery: allowed primitives, the fitter's decoders, offline data per method."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from garmentfw.config.recipes import compose_recipe
from garmentfw.errors import ConfigError
from garmentfw.learning import KINDS, load_offline
from garmentfw.rewards import CoverageReward
from garmentfw.spatial import TransformSet, transform_set
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import PrimitiveKind
from garmentfw.valuemaps import (
    FactorizedUNet,
    MissingTargetError,
    UNetPreset,
    ValueMapConfig,
    ValueMapFitter,
    ValueMapInputs,
    ValueMapPolicy,
    load_weights,
    seeded,
)

TINY = UNetPreset(widths=(4, 8), stem_stride=4)
BOTH = (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)


def _policy(**config):
    inputs = ValueMapInputs(transform_set("standard"))
    network = seeded(lambda: FactorizedUNet(inputs.channels, TINY, encoders=2), 0)
    return ValueMapPolicy(ValueMapConfig(**config), network, inputs, [0.5, 0.5], BOTH, name="tiny")


@pytest.fixture(scope="module")
def shirt():
    return garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))


@pytest.mark.parametrize("only", [PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE])
def test_a_restricted_policy_only_chooses_its_primitive(shirt, only):
    greedy = _policy(primitives=(only.value,))
    assert set(greedy.combine(greedy.value_maps(shirt))) == {only}
    explorer = _policy(primitives=(only.value,), explore=True)
    explorer.reset(seed=2)
    kinds = {greedy.act(shirt).kind} | {explorer.act(shirt).kind for _ in range(8)}
    assert kinds == {only}
    free = _policy(explore=True)
    free.reset(seed=2)
    assert {free.act(shirt).kind for _ in range(12)} == set(BOTH)  # epsilon 1: both primitives


def test_unknown_or_missing_primitives_fail_in_one_line():
    with pytest.raises(ConfigError, match="choose one or both"):
        ValueMapConfig(primitives=("fold",))
    with pytest.raises(ConfigError, match="choose one or both"):
        ValueMapConfig(primitives=())
    inputs = ValueMapInputs(transform_set("standard"))
    net = FactorizedUNet(inputs.channels, TINY, encoders=1, primitives=1)
    with pytest.raises(ConfigError, match="decoders for"):
        ValueMapPolicy(ValueMapConfig(primitives=("pick_place",)), net, inputs, [1.0],
                        (PrimitiveKind.FLING,), name="fling-only")


def test_the_fitter_reads_the_executed_primitives_decoder():
    inputs = ValueMapInputs(transform_set("standard"), height=False)
    net = FactorizedUNet(inputs.channels, TINY, encoders=1)
    fitter = ValueMapFitter(ValueMapConfig(primitives=("fling",)), net, inputs,
                            [("coverage", "delta_coverage", 1.0)], BOTH)
    assert fitter.kinds == (PrimitiveKind.FLING,)
    size = 128
    batch = {"rgb": np.zeros((2, size, size, 3), np.uint8), "depth": np.ones((2, size, size)),
             "mask": np.ones((2, size, size), bool),
             "intrinsics": np.repeat(np.eye(3)[None], 2, 0),
             "world_from_camera": np.repeat(np.eye(4)[None], 2, 0),
             "kind": np.array([KINDS.index(k) for k in BOTH], np.int8),
             "transform_index": np.array([3, 3], np.int32),
             "pixel": np.array([[40, 50], [40, 50]], np.int32),
             "term.delta_coverage": np.array([0.1, -0.1], np.float32)}
    maps = net(inputs.training_batch(inputs.batch_images(batch), batch["transform_index"],
                                     torch.device("cpu")))
    predicted = fitter.predictions(batch)
    assert torch.allclose(predicted[:, 0], torch.stack([maps[0, 0, 0, 40, 50], maps[1, 0, 1, 40, 50]]))


def test_offline_data_keeps_the_policys_primitives_and_takes_the_runs_reward(tmp_path):
    from garmentfw.record import iter_episodes
    from garmentfw.rollout.runner import run_recipe

    run_recipe(compose_recipe("config", ["sim=fake", "task=fake", "policy=scripted", "episodes=3",
                                         "max_steps=4", "num_workers=1", "snapshots=false"]),
               tmp_path / "scripted")
    recorded = [step for episode in iter_episodes(tmp_path / "scripted", frames=False)
                for step in episode.steps]
    flings = sum(step.action.kind is PrimitiveKind.FLING for step in recorded)
    assert 0 < flings < len(recorded)
    transforms = transform_set("standard")
    data = load_offline([tmp_path / "scripted"], transforms, kinds=(PrimitiveKind.PICK_PLACE,),
                        reward=CoverageReward())
    assert data.other_primitive == flings
    assert len(data.transitions) == len(recorded) - flings - data.too_far
    assert {t.kind for t in data.transitions} == {PrimitiveKind.PICK_PLACE}
    for transition in data.transitions:
        terms = transition.reward_terms
        assert set(terms) == {"coverage", "coverage_before", "delta_coverage"}  # re-scored
        assert terms["delta_coverage"] == pytest.approx(terms["coverage"] - terms["coverage_before"])
    recorded_terms = load_offline([tmp_path / "scripted"], transforms).transitions[0].reward_terms
    assert "delta_r_cik" in recorded_terms  # no reward given: the recorded (CIK) terms


def test_weights_of_another_network_fail_in_one_line_naming_a_tensor():
    three, two = FactorizedUNet(5, TINY, encoders=3), FactorizedUNet(5, TINY, encoders=2)
    with pytest.raises(ConfigError, match=r"checkpoint X does not fit this network \(down\.0\.0\.weight is") as caught:
        load_weights(two, {f"value.{k}": v for k, v in three.state_dict().items()}, what="checkpoint X")
    assert "\n" not in str(caught.value)
    load_weights(two, FactorizedUNet(5, TINY, encoders=2).state_dict(), what="the same shape")


def test_a_greedy_action_reports_each_maps_spread_over_the_valid_pixels(shirt):
    policy = _policy()
    action = policy.act(shirt)
    spread = action.info["map_spread"]
    assert set(spread) == {"e0", "e1", "value"}
    raw, masks = policy.value_maps(shirt), policy.masks(shirt)
    for e in range(2):
        pooled = torch.cat([raw[:, e, BOTH.index(k)][torch.as_tensor(masks.for_kind(k))]
                            for k in BOTH])
        assert spread[f"e{e}"] == pytest.approx(float(pooled.double().std()), rel=1e-5) and spread[f"e{e}"] > 0
    combined = policy.combine(raw)
    value = torch.cat([combined[k][torch.as_tensor(masks.for_kind(k))] for k in BOTH])
    assert spread["value"] == pytest.approx(float(value.double().std()), rel=1e-5)
    with pytest.raises(ValueError, match="encoder names"):
        inputs = ValueMapInputs(transform_set("standard"))
        ValueMapPolicy(ValueMapConfig(), FactorizedUNet(inputs.channels, TINY, encoders=2), inputs,
                       [0.5, 0.5], BOTH, name="tiny", encoders=["only_one"])


def test_held_out_slopes_weight_the_maps_at_decision_time(shirt):
    policy = _policy(runtime="torch", calibrate_heads="slope")
    raw = policy.value_maps(shirt)
    kind = PrimitiveKind.FLING
    policy.set_head_scales({"slope": {"e0": 1.0, "e1": 0.0}, "explained": {"e0": 0.0}})
    assert torch.allclose(policy.combine(raw)[kind], 0.5 * raw[:, 0, 0])  # e1 predicted nothing
    policy.set_head_scales({"slope": {"e1": 0.5}})  # e0 keeps factor 1
    assert torch.allclose(policy.combine(raw)[kind], 0.5 * raw[:, 0, 0] + 0.25 * raw[:, 1, 0])
    policy.set_head_scales({"e1": 0.5})  # a checkpoint from before the rules: slope factors
    assert torch.allclose(policy.combine(raw)[kind], 0.5 * raw[:, 0, 0] + 0.25 * raw[:, 1, 0])
    policy.set_head_scales({"slope": {"e0": 0.0, "e1": 0.0}})  # no map vouched for: the weights alone
    assert torch.allclose(policy.combine(raw)[kind], 0.5 * raw[:, 0, 0] + 0.5 * raw[:, 1, 0])
    explained = _policy(runtime="torch", calibrate_heads="explained")
    explained.set_head_scales({"slope": {"e0": 1.0, "e1": 0.0}, "explained": {"e0": 0.0, "e1": 0.4}})
    assert torch.allclose(explained.combine(raw)[kind], 0.2 * raw[:, 1, 0])
    paper = _policy(runtime="torch", calibrate_heads="off")
    paper.set_head_scales({"slope": {"e0": 1.0, "e1": 0.0}})
    assert paper.head_scales == {} and torch.allclose(paper.combine(raw)[kind], policy.combine(raw)[kind])


def test_without_the_goal_a_turned_garment_looks_unturned_under_the_opposite_transform():
    """Why a rotation-equivariant input cannot show IoU or keypoint distance to the goal."""
    turn = 0.6
    inputs = ValueMapInputs(TransformSet(rotations_rad=(0.0, turn, -turn), scales=(1.0,)),
                            target_channel=True)
    cpu = torch.device("cpu")
    flat = inputs.decision_batch(garment_observation("long_sleeve"), cpu).numpy()
    turned = inputs.decision_batch(garment_observation("long_sleeve", rotation_rad=turn), cpu).numpy()
    garment = [float(np.abs(turned[k, :4] - flat[0, :4]).mean()) for k in range(3)]
    goal = [float(np.abs(turned[k, 4] - flat[0, 4]).mean()) for k in range(3)]
    same = int(np.argmin(garment))
    assert same != 0 and garment[same] < 0.1 * min(garment[0], garment[3 - same])
    assert goal[same] > 20 * garment[same]  # the goal channel tells the two apart
    assert np.array_equal(flat[0, 4] > 0.5, garment_observation("long_sleeve").target.mask)


def test_the_goal_channel_needs_a_goal_mask():
    import dataclasses

    inputs = ValueMapInputs(transform_set("standard"), target_channel=True)
    assert inputs.channels == 5 and ValueMapInputs(transform_set("standard")).channels == 4
    blind = dataclasses.replace(garment_observation("long_sleeve"), target=None)
    with pytest.raises(MissingTargetError, match="no goal mask") as caught:
        inputs.decision_batch(blind, torch.device("cpu"))
    assert "\n" not in str(caught.value)
    for batch in ({"rgb": np.zeros((1, 4, 4, 3), np.uint8)},  # a buffer saved without goals
                  {"target_known": np.array([True, False])}):  # a LeRobot transition among them
        with pytest.raises(MissingTargetError, match="LeRobot"):
            inputs.batch_images(batch)
