"""APS-Net's learner on transitions of a fake-simulator episode: targets, learning, resume."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from garmentfw_apsnet import APSNetConfig, APSNetLearner, APSNetPolicy

from garmentfw.learning import Transition, load_checkpoint, save_checkpoint, stack_transitions
from garmentfw.metrics import CoverageMetric, IoUMetric
from garmentfw.primitives import Fling, PickPlace
from garmentfw.rewards import CIKReward
from garmentfw.rollout import run_episode
from garmentfw.rollout.forwarding import ForwardingSink
from garmentfw.testing import FakeSimulator, FakeTaskSampler
from garmentfw.types import EpisodeMeta, PrimitiveKind, StepRecord


class _Collect(ForwardingSink):
    def __init__(self) -> None:
        super().__init__(None)
        self.steps: list[StepRecord] = []

    def write(self, step: StepRecord) -> None:
        self.steps.append(step)


@pytest.fixture(scope="module")
def batch():
    """Six exploring APS-Net steps (two episodes) on the fake simulator, as one batch."""
    transitions = []
    for episode in range(2):
        sink = _Collect()
        task = FakeTaskSampler().sample(np.random.default_rng(episode))
        run_episode(sim=FakeSimulator(), policy=APSNetPolicy(APSNetConfig(explore=True)),
                    primitives={PrimitiveKind.FLING: Fling(), PrimitiveKind.PICK_PLACE: PickPlace()},
                    meta=EpisodeMeta(episode_id=f"aps-{episode}", task=task, seed=episode),
                    metrics=[CoverageMetric(), IoUMetric()], reward=CIKReward(), sink=sink,
                    max_steps=3)
        transitions += [Transition.from_step(step) for step in sink.steps]
    return stack_transitions(transitions)


def test_targets_are_each_encoders_reward_change(batch):
    learner = APSNetLearner()
    targets = learner.targets(batch).numpy()
    assert targets.shape == (6, 3)
    assert np.allclose(targets[:, 0], batch["term.delta_r_c"])
    assert np.allclose(targets[:, 2], batch["term.delta_r_k"])
    assert np.abs(targets).max() > 0.0  # the steps changed the garment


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
