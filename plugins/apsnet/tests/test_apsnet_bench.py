"""``garmentfw bench policy``: its fields, on a quick setting."""

from __future__ import annotations

from garmentfw_apsnet.bench import env_steps_per_h, measure


def test_the_benchmark_reports_its_fields():
    result = measure(rounds=1, paper=False, rollout_episodes=0)
    assert result["decision_ms_cpu_preset"] > 0 and result["update_ms"] > 0
    assert set(result["breakdown_ms"]) == {"masks", "inputs", "network", "select"}
    assert result["network_ratio"] > 0
    assert result["env_steps_per_h"] is None and result["decision_ms_paper_preset"] is None


def test_rollout_throughput_counts_the_steps_of_the_episodes():
    rate = env_steps_per_h(2, 1, ("sim=fake", "task=fake", "max_steps=2"))
    assert 0 < rate < 3600 * 1000
