"""The plugins serve their recipe options through the search-path hook, on the core's budgets."""

from __future__ import annotations

import pytest

from garmentfw.cli.recipes import groups
from garmentfw.config.recipes import compose_recipe, plugin_recipe_dirs, recipes_dir


def test_plugin_options_come_from_the_plugins_not_the_core():
    names = {folder.parent.name for folder in plugin_recipe_dirs()}
    assert {"garmentfw_apsnet", "garmentfw_flingbot", "garmentfw_cloth_funnels"} <= names
    assert not (recipes_dir() / "policy").exists()
    options = groups()
    assert {"apsnet_cpu", "sfling_cpu", "flingbot_cpu", "cloth_funnels_cpu"} <= set(options["policy"])
    assert {"budget_cpu", "budget_paper", "apsnet_cpu", "flingbot", "cloth_funnels_cpu"} <= set(options["train"])
    assert set(options["weights"]) == {"a02_b02", "a02_b04", "a04_b02", "a04_b04", "a06_b02"}


@pytest.mark.parametrize(("train", "policy", "reward", "steps", "preset"), [
    ("apsnet_cpu", "apsnet", "cik", 4500, "cpu"),
    ("sfling_cpu", "apsnet", "cik", 4500, "cpu"),
    ("flingbot_cpu", "flingbot", "coverage", 4500, "cpu"),
    ("cloth_funnels_cpu", "cloth_funnels", "funnels", 4500, "cpu"),
    ("flingbot", "flingbot", "coverage", 100000, "paper"),
])
def test_every_method_trains_on_the_shared_budget(train, policy, reward, steps, preset):
    cfg = compose_recipe("config", [f"+train={train}"])
    assert (cfg.policy.name, cfg.reward.name) == (policy, reward)
    assert (cfg.train.env_steps, cfg.policy.preset, cfg.task.name) == (steps, preset, "crumpled")
    budget = compose_recipe("config", [f"+train=budget_{preset}", f"policy={policy}"])
    assert cfg.train == budget.train and cfg.max_steps == budget.max_steps
