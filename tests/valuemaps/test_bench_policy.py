"""``garmentfw bench policy``: its fields for every value-map policy, on a quick setting."""

from __future__ import annotations

import pytest

from garmentfw.bench.policy import env_steps_per_h, measure, value_map_policies
from garmentfw.errors import ConfigError


def test_the_benchmark_reports_every_value_map_policy():
    from garmentfw.hooks.manager import autoload_disabled

    if autoload_disabled():
        pytest.skip("needs a plugin: the value-map policies apsnet, flingbot, cloth_funnels")
    names = set(value_map_policies())
    assert {"apsnet", "flingbot", "cloth_funnels"} <= names
    assert "random" not in names and "scripted" not in names  # no learner, no value maps
    result = measure(rounds=1, paper=False, rollout_episodes=0, policies=["flingbot"])
    (row,) = result["policies"].values()
    assert row["decision_ms"] > 0 and row["update_ms"] > 0 and row["transforms"] == 85
    assert set(row["breakdown_ms"]) == {"masks", "inputs", "network", "select"}
    assert row["network_ratio"] > 0 and result["baseline_unet_ms"] > 0
    assert row["env_steps_per_h"] is None and row["decision_ms_paper_preset"] is None
    with pytest.raises(ConfigError, match="known: apsnet"):
        measure(rounds=1, paper=False, rollout_episodes=0, policies=["random"])


def test_rollout_throughput_counts_the_steps_of_the_episodes():
    rate = env_steps_per_h("apsnet", 2, 1, ("sim=fake", "task=fake", "max_steps=2"))
    assert 0 < rate < 3600 * 1000


def test_the_workers_benchmark_rates_each_count_against_one_worker():
    from garmentfw.bench.workers import PAPER_ENV_STEPS
    from garmentfw.bench.workers import measure as measure_workers

    result = measure_workers(["apsnet"], [2], episodes_per_worker=1,
                             overrides=["sim=fake", "task=fake", "max_steps=2"])
    one, two = result["rows"]
    assert (one["workers"], two["workers"]) == (1, 2) and (one["episodes"], two["episodes"]) == (1, 2)
    assert one["speedup"] == 1.0 and two["speedup"] == two["env_steps_per_h"] / one["env_steps_per_h"]
    assert two["efficiency"] == two["speedup"] / 2
    assert two["hours_100k"] == PAPER_ENV_STEPS / two["env_steps_per_h"] > 0
    with pytest.raises(ConfigError, match="worker counts >= 1"):
        measure_workers(["apsnet"], [0])
