"""`garmentfw bench repeat`: the share of a reward term that the state and action do not decide."""

from __future__ import annotations

import json

import numpy as np
import pytest
from garmentfw_sapien_cloth.bench.repeat import between_share, variance_shares

from garmentfw.cli.main import main


def test_the_share_is_the_pooled_within_variance_over_the_total():
    groups = [np.array([0.0, 0.2]), np.array([1.0, 1.2]), np.array([2.0])]
    shares = variance_shares(groups)
    values = np.array([0.0, 0.2, 1.0, 1.2, 2.0])
    assert shares["total_var"] == pytest.approx(values.var(ddof=1))
    assert shares["within_var"] == pytest.approx((0.02 + 0.02) / 2)  # one dof per pair
    assert shares["share"] == pytest.approx(0.02 / values.var(ddof=1))
    same = variance_shares([np.array([0.5, 0.5]), np.array([0.1, 0.1])])
    assert same["within_var"] == 0.0 and same["share"] == 0.0
    noise = variance_shares([np.random.default_rng(0).normal(size=50) for _ in range(20)])
    assert 0.8 < noise["share"] < 1.2


def test_the_task_share_is_the_sum_of_squares_between_the_means():
    # means 0.1 and 1.1 about 0.6: 4 * 0.25 = 1.0 between; total 0.36 + 0.16 + 0.16 + 0.36
    assert between_share([np.array([0.0, 0.2]), np.array([1.0, 1.2])]) == pytest.approx(1.0 / 1.04)
    assert between_share([np.array([0.0, 1.0]), np.array([1.0, 0.0])]) == 0.0
    assert between_share([np.array([3.0, 3.0]), np.array([1.0, 1.0])]) == pytest.approx(1.0)


def test_the_same_fling_from_the_same_reset_repeats_its_reward_exactly(capsys):
    assert main(["bench", "repeat", "--tasks", "1", "--flings", "1", "--repeats", "2",
                 "--jitter-m", "0", "--json"]) == 0
    report = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert report["outcomes_kept"] == 2 and report["skipped"] == 0
    first, second = report["outcomes"]
    assert {k: v for k, v in first.items() if k != "repeat"} == \
        {k: v for k, v in second.items() if k != "repeat"}
    assert report["delta_r_k"]["within_var"] == 0.0
    assert np.isnan(report["delta_r_k"]["task_share"])  # one task, no spread: undefined
