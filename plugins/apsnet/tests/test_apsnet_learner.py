"""APS-Net's learner on transitions of a fake-simulator episode: targets, learning, resume."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from garmentfw_apsnet import APSNetConfig, APSNetLearner, APSNetPolicy

from garmentfw.learning import load_checkpoint, save_checkpoint
from garmentfw.primitives import Fling, PickPlace
from garmentfw.rewards import CIKReward
from garmentfw.testing import fake_transitions
from garmentfw.types import PrimitiveKind


@pytest.fixture(scope="module")
def batch():
    """Six exploring APS-Net steps (two episodes) on the fake simulator, as one batch."""
    return fake_transitions(lambda: APSNetPolicy(APSNetConfig(explore=True)),
                            {PrimitiveKind.FLING: Fling(), PrimitiveKind.PICK_PLACE: PickPlace()},
                            CIKReward())


def test_targets_are_each_encoders_reward_change(batch):
    learner = APSNetLearner()
    targets = learner.targets(batch).numpy()
    assert targets.shape == (6, 3)
    assert np.allclose(targets[:, 0], batch["term.delta_r_c"])
    assert np.allclose(targets[:, 2], batch["term.delta_r_k"])
    assert np.abs(targets).max() > 0.0  # the steps changed the garment


def test_regress_after_targets_each_terms_value_after_the_step(batch):
    after = APSNetLearner(APSNetConfig(regress="after")).targets(batch).numpy()
    for column, term in enumerate(("r_c", "r_i", "r_k")):
        assert np.allclose(after[:, column], batch[f"term.{term}"])
        assert np.allclose(after[:, column] - batch[f"term.{term}_before"],
                           batch[f"term.delta_{term}"], atol=1e-6)
    heads = APSNetLearner(APSNetConfig(regress="after")).head_targets(batch)
    assert set(heads) == {"coverage", "iou", "keypoint", "value"}
    assert np.allclose(heads["value"], after @ np.array([0.2, 0.4, 0.4]))


def test_the_learner_fits_a_fixed_batch(batch):
    learner = APSNetLearner()
    first = learner.update(batch)["loss"]
    for _ in range(40):
        last = learner.update(batch)
    assert last["loss"] < 0.1 * first, (first, last)
    assert set(last) == {"loss", "loss_coverage", "loss_iou", "loss_keypoint"}
    weighted = APSNetLearner(APSNetConfig(target="weighted", keypoint_reward=False))
    assert set(weighted.update(batch)) == {"loss", "loss_coverage", "loss_iou"}


def test_a_saved_learner_continues_exactly(batch, tmp_path):
    learner = APSNetLearner()
    for _ in range(2):
        learner.update(batch)
    save_checkpoint(tmp_path / "ckpt", learner.state(), step=2, config={"env_steps": 6})
    expected = learner.update(batch)["loss"]
    resumed = APSNetLearner()
    resumed.load_state(load_checkpoint(tmp_path / "ckpt").learner)
    assert resumed.update(batch)["loss"] == expected
    policy = APSNetPolicy(APSNetConfig(checkpoint=str(tmp_path / "ckpt")))
    weights = load_checkpoint(tmp_path / "ckpt").learner.weights
    name = next(iter(policy.network.state_dict()))
    assert torch.equal(policy.network.state_dict()[name], weights[f"value.{name}"])
    assert policy.env_steps == 6
