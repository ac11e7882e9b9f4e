"""The held-out check: a head that learned its target beats the mean predictor; one fed noise is flagged."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from garmentfw.learning import ReplayBuffer, Transition
from garmentfw.learning.heldout import (
    UNLEARNED_RATIO,
    HeadCheck,
    check_heads,
    is_held_out,
    log_row,
    unlearned_heads,
)
from garmentfw.learning.learner import CheckedLearner
from garmentfw.learning.transitions import TERM_PREFIX
from garmentfw.types import PrimitiveKind


class BrightnessLearner:
    """Regresses each reward term linearly on the image's mean brightness (Adam, torch)."""

    def __init__(self, terms: tuple[str, ...]) -> None:
        self.terms = terms
        self.weights = torch.zeros(len(terms), 2, requires_grad=True)
        self.optimizer = torch.optim.Adam([self.weights], lr=0.05)

    def _features(self, batch):
        brightness = torch.as_tensor(batch["rgb"], dtype=torch.float32).mean((1, 2, 3)) / 255.0
        return torch.stack([brightness, torch.ones_like(brightness)], 1)  # (B, 2)

    def _targets(self, batch):
        return torch.as_tensor(np.stack([batch[TERM_PREFIX + t] for t in self.terms], 1),
                               dtype=torch.float32)

    def update(self, batch):
        loss = ((self._features(batch) @ self.weights.T - self._targets(batch)) ** 2).mean()
        self.optimizer.zero_grad()
        loss.backward()
        self.optimizer.step()
        return {"loss": float(loss)}

    def head_targets(self, batch):
        return {t: np.asarray(batch[TERM_PREFIX + t], np.float64) for t in self.terms}

    @torch.no_grad()
    def head_predictions(self, batch):
        predicted = (self._features(batch) @ self.weights.T).numpy()
        return {t: predicted[:, k].astype(np.float64) for k, t in enumerate(self.terms)}

    def state(self):
        raise NotImplementedError

    def load_state(self, state):
        raise NotImplementedError

    def policy_weights(self):
        return {}


def _transitions(count: int, seed: int) -> list[Transition]:
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        level = rng.uniform(0.1, 0.9)
        rgb = np.clip(rng.normal(255 * level, 10, (16, 16, 3)), 0, 255).astype(np.uint8)
        terms = {"learnable": 2.0 * level - 1.0 + rng.normal(0, 0.05), "noise": rng.normal()}
        out.append(Transition(episode_id=f"ep{i // 10}", step_index=i % 10, rgb=rgb,
                              depth=np.ones((16, 16), np.float32), mask=np.ones((16, 16), bool),
                              kind=PrimitiveKind.FLING, transform_index=0, pixel=(8, 8),
                              reward=0.0, reward_terms=terms))
    return out


def test_a_learned_head_beats_the_mean_and_a_head_fed_noise_is_flagged():
    learner = BrightnessLearner(("learnable", "noise"))
    assert isinstance(learner, CheckedLearner)
    train, holdout = ReplayBuffer(500), ReplayBuffer(200)
    for t in _transitions(500, seed=0):
        (holdout if is_held_out(0, t.episode_id, t.step_index, 0.2) else train).add(t)
    assert 60 <= len(holdout) <= 140 and len(train) + len(holdout) == 500
    before = check_heads(learner, holdout, train, 128)
    assert unlearned_heads(before) == ["learnable", "noise"]  # untrained: both flagged
    rng = np.random.default_rng(1)
    for _ in range(400):
        learner.update(train.sample(32, rng))
    checks = check_heads(learner, holdout, train, 128)
    after = {c.head: c for c in checks}
    assert after["learnable"].ratio < 0.1  # the image shows it: far better than the mean
    assert after["noise"].ratio >= UNLEARNED_RATIO  # nothing to learn: no better than the mean
    assert unlearned_heads(checks) == ["noise"]
    row = log_row(checks)
    assert row["holdout_ratio_learnable"] == pytest.approx(
        row["holdout_mse_learnable"] / row["holdout_mean_mse_learnable"])
    assert row["holdout_count"] == after["noise"].count == len(holdout)
    # the maps' decision-time factors: the learnable head's slope near 1, the noise head's near 0
    from garmentfw.learning.heldout import Calibration, factors_by_rule, head_scales

    learnable, noise = after["learnable"], after["noise"]
    assert 0.9 < learnable.slope < 1.1 and learnable.slope_se < 0.05
    assert abs(noise.slope) < 2.0 * noise.slope_se  # no slope the held-out targets vouch for
    scales = head_scales(checks)
    assert set(scales) == {"learnable", "noise"} and scales["learnable"] > 0.85
    assert scales["noise"] == 0.0 and row["holdout_slope_noise"] == noise.slope
    assert head_scales(checks, minimum_count=len(holdout) + 1) == {}  # too few held out yet
    explained = head_scales(checks, Calibration.EXPLAINED)  # the explained share, 1 - ratio
    assert explained["learnable"] == pytest.approx(1.0 - learnable.ratio) and explained["learnable"] > 0.8
    assert explained["noise"] == 0.0  # no better than the mean: no say
    assert head_scales(checks, Calibration.OFF) == {}
    assert factors_by_rule(checks) == {"slope": scales, "explained": explained}


def test_the_split_is_a_stable_share_by_seed_episode_and_step():
    picks = [is_held_out(3, f"e{i}", j, 0.1) for i in range(200) for j in range(10)]
    assert 0.08 < np.mean(picks) < 0.12
    assert picks == [is_held_out(3, f"e{i}", j, 0.1) for i in range(200) for j in range(10)]
    assert picks != [is_held_out(4, f"e{i}", j, 0.1) for i in range(200) for j in range(10)]
    assert not any(is_held_out(3, "e", j, 0.0) for j in range(100))


def test_a_constant_target_has_no_ratio_and_is_not_flagged_and_empty_buffers_check_nothing():
    import math

    from garmentfw.learning.heldout import log_row, unlearned_heads

    constant = HeadCheck("off", mse=0.1, mean_mse=0.0, count=3)  # e.g. a reward term that is off
    assert constant.constant and math.isnan(constant.ratio)
    noise = HeadCheck("noise", mse=0.2, mean_mse=0.2, count=3)
    assert unlearned_heads((constant, noise)) == ["noise"]
    assert "holdout_ratio_off" not in log_row((constant,)) and log_row((constant,))["holdout_mse_off"] == 0.1
    assert check_heads(BrightnessLearner(("learnable",)), ReplayBuffer(4), ReplayBuffer(4), 8) == ()
