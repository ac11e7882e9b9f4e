"""Transitions from episode steps, and their columnar form."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from garmentfw.errors import GarmentfwError
from garmentfw.learning import (
    KINDS,
    TERM_PREFIX,
    NotATrainingStepError,
    Transition,
    TransitionSchema,
    stack_transitions,
)
from garmentfw.types import PrimitiveKind

IMAGE = 32  # the episode fixture's image size


def test_transition_keeps_the_before_images_choice_terms_and_flags(steps):
    assert len(steps) == 3
    for step in steps:
        t = Transition.from_step(step)
        assert np.array_equal(t.rgb, step.before.rgb) and t.rgb.dtype == np.uint8
        assert np.array_equal(t.depth, step.before.depth) and t.depth.dtype == np.float32
        assert np.array_equal(t.mask, step.before.mask) and t.mask.dtype == bool
        assert t.rgb.shape == (IMAGE, IMAGE, 3)  # the observation once, not the transformed stack
        assert t.kind is step.action.kind
        assert step.action.choice is not None
        assert t.transform_index == step.action.choice.transform_index
        assert [t.transform_index, *t.pixel] == step.action.info["transformed_pixel"]
        assert t.reward == step.reward
        assert dict(t.reward_terms) == {k: float(v) for k, v in step.reward_terms.items()}
        assert {"r_c", "r_i", "r_k", "r_c_before", "delta_r_c", "delta_r_cik"} <= set(t.reward_terms)
        assert (t.terminated, t.truncated, t.reachable) == (step.terminated, step.truncated, step.reachable)
        assert (t.episode_id, t.step_index) == ("learn-0000", step.index)
    assert Transition.from_step(steps[-1]).truncated  # the step limit ended the episode


def test_a_step_without_a_spatial_choice_is_refused(steps):
    step = steps[0]
    bare = dataclasses.replace(step, action=dataclasses.replace(step.action, choice=None))
    with pytest.raises(NotATrainingStepError, match="no spatial choice") as caught:
        Transition.from_step(bare)
    assert isinstance(caught.value, GarmentfwError) and "\n" not in str(caught.value)
    assert "step 0 of episode 'learn-0000'" in str(caught.value)


def test_a_choice_without_its_pixel_or_with_another_transform_is_refused(steps):
    step = steps[0]
    no_pixel = dataclasses.replace(step, action=dataclasses.replace(step.action, info={}))
    with pytest.raises(NotATrainingStepError, match="transformed_pixel"):
        Transition.from_step(no_pixel)
    k, row, col = step.action.info["transformed_pixel"]
    other = dataclasses.replace(step, action=dataclasses.replace(
        step.action, info={"transformed_pixel": [k + 1, row, col]}))
    with pytest.raises(NotATrainingStepError, match=f"transform {k + 1} but the spatial choice says transform {k}"):
        Transition.from_step(other)


def test_only_numeric_terms_are_kept(make_transition):
    t = dataclasses.replace(make_transition(0), reward_terms={"b": 2, "a": np.float32(0.5), "ok": True,
                                                              "note": "text", "none": None})
    assert dict(t.reward_terms) == {"a": 0.5, "b": 2.0, "ok": 1.0}
    assert list(t.reward_terms) == ["a", "b", "ok"]  # sorted: the buffer's column order


def test_mismatched_images_are_refused(make_transition):
    t = make_transition(0)
    with pytest.raises(ValueError, match="must agree"):
        dataclasses.replace(t, depth=np.zeros((4, 4), np.float32))


def test_columns_have_fixed_dtypes_and_one_row_per_transition(steps):
    transitions = [Transition.from_step(s) for s in steps]
    batch = stack_transitions(transitions)
    schema = TransitionSchema.of(transitions[0])
    for name, (shape, dtype) in schema.columns().items():
        assert batch[name].dtype == dtype and batch[name].shape == (3, *shape), name
    assert [KINDS[c] for c in batch["kind"]] == [t.kind for t in transitions]
    assert KINDS[:2] == (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
    assert np.array_equal(batch["pixel"], [t.pixel for t in transitions])
    assert np.allclose(batch[TERM_PREFIX + "delta_r_cik"], [t.reward_terms["delta_r_cik"] for t in transitions])
    assert batch["episode_id"].tolist() == ["learn-0000"] * 3
    one = schema.row_bytes()
    assert one == sum(a[:1].nbytes for a in batch.values())
    assert one >= IMAGE * IMAGE * (3 + 4 + 1)


def test_a_transition_of_another_reward_does_not_fit_the_schema(make_transition):
    schema = TransitionSchema.of(make_transition(0))
    other = dataclasses.replace(make_transition(1), reward_terms={"coverage": 0.3})
    with pytest.raises(ValueError, match="one reward per buffer"):
        schema.row(other)


def test_a_steps_goal_mask_is_kept_and_its_buffer_round_trips_it(steps, tmp_path):
    from garmentfw.learning import ReplayBuffer

    kept = [Transition.from_step(s) for s in steps]
    for step, t in zip(steps, kept, strict=True):
        assert step.before.target is not None and t.target_mask is not None
        assert np.array_equal(t.target_mask, step.before.target.mask) and t.target_mask.any()
    batch = stack_transitions(kept)
    assert batch["target_mask"].shape == (3, IMAGE, IMAGE) and batch["target_mask"].dtype == bool
    buffer = ReplayBuffer(4)
    buffer.extend(kept)
    buffer.save(tmp_path / "saved")
    loaded = ReplayBuffer.load(tmp_path / "saved")
    assert loaded.schema is not None and loaded.schema.target
    assert np.array_equal(loaded.contents()["target_mask"], batch["target_mask"])


def test_a_transition_without_a_goal_mask_is_stored_as_unknown_and_old_schemas_have_none(steps):
    with_goal = Transition.from_step(steps[0])
    without = dataclasses.replace(with_goal, target_mask=None)  # e.g. from a LeRobot dataset
    batch = stack_transitions([with_goal, without])
    assert batch["target_known"].tolist() == [True, False] and not batch["target_mask"][1].any()
    old = TransitionSchema.from_json({"image_shape": [IMAGE, IMAGE],
                                      "term_names": list(with_goal.reward_terms)})
    assert not old.target and not {"target_mask", "target_known"} & set(old.columns())
    assert "target_mask" not in old.row(with_goal)  # a goal is dropped where none is kept
    assert TransitionSchema.from_json(TransitionSchema.of(with_goal).to_json()).target
    with pytest.raises(ValueError, match="target_mask"):
        dataclasses.replace(with_goal, target_mask=np.zeros((IMAGE, IMAGE + 1), bool))
