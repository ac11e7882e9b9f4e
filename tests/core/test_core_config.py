"""Hydra composition: registry-fed ConfigStore, one-line errors, the run directory, sweeps."""

import json
import textwrap

import pytest

from garmentfw import registry
from garmentfw.cli.main import main
from garmentfw.config import component_config, register_configs
from garmentfw.config.recipes import compose_recipe
from garmentfw.errors import ConfigError
from garmentfw.hooks import manager
from garmentfw.registry import ComponentKind

RECIPE = textwrap.dedent("""
    defaults:
      - garmentfw_run_schema
      - sim: fake
      - task: fake
      - policy: test_policy
      - primitive@primitives.pick_place: test_pick_place
      - _self_
    seed: 0
    episodes: 2
    max_steps: 2
    snapshots: true
    hydra:
      run:
        dir: ${oc.env:GFW_OUT}/run
      sweep:
        dir: ${oc.env:GFW_OUT}/sweep
        subdir: ${hydra.job.num}
      job:
        chdir: false
""")

PLUGIN = textwrap.dedent("""
    from dataclasses import dataclass

    import numpy as np

    from garmentfw.camera import pixel_to_world
    from garmentfw.types import PrimitiveAction, PrimitiveKind

    class Policy:
        def reset(self, *, seed):
            self.rng = np.random.default_rng(seed)

        def act(self, observation):
            rows, cols = np.nonzero(observation.mask)
            i = self.rng.integers(rows.size)
            px = np.array([[rows[i], cols[i]]], float)
            pick = pixel_to_world(observation.camera, px)
            return PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=pick,
                                   places_world=pick + [0.05, 0, 0], picks_pixel=px)

    def make():
        return Policy()

    @dataclass
    class PullConfig:
        pull_m: float = 0.1
        label: str = "x"

    def make_pull(config):
        from garmentfw.primitives import PickPlace

        primitive = PickPlace()
        primitive.pull_m = config.pull_m
        return primitive

    from garmentfw.hooks import hookimpl
    from garmentfw.registry import ComponentFactory

    @hookimpl
    def garmentfw_register_primitives():
        return {"test_pick_place": ComponentFactory(target=make_pull, config=PullConfig)}

    @hookimpl
    def garmentfw_register_policies():
        return {"test_policy": ComponentFactory(target=make)}

    @hookimpl
    def garmentfw_recipe_search_paths():
        import os
        return ["file://" + os.environ["GFW_EXTRA_CONF"]]
""")


@pytest.fixture
def recipes(tmp_path, monkeypatch):
    folder = tmp_path / "recipes"
    folder.mkdir()
    (folder / "config.yaml").write_text(RECIPE)
    (tmp_path / "gfw_tests_core_plugin.py").write_text(PLUGIN)
    info = tmp_path / "gfw_tests_core-0.0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: gfw-tests-core\nVersion: 0.0.1\n")
    (info / "entry_points.txt").write_text("[garmentfw]\ncore_tests = gfw_tests_core_plugin\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))  # joblib workers find the plugin too
    monkeypatch.setenv("GARMENTFW_RECIPES", str(folder))
    monkeypatch.setenv("GFW_OUT", str(tmp_path / "out"))
    extra = tmp_path / "extra_conf" / "policy"
    extra.mkdir(parents=True)
    (extra / "tuned.yaml").write_text("name: test_policy\n")
    monkeypatch.setenv("GFW_EXTRA_CONF", str(extra.parent))
    manager.reset()
    return tmp_path


def test_component_fields_are_overridable_and_validated(recipes):
    cfg = compose_recipe("config", ["primitives.pick_place.pull_m=0.25"])
    entry, config = component_config(ComponentKind.PRIMITIVE, cfg.primitives.pick_place)
    assert entry.name == "test_pick_place"
    assert type(config).__name__ == "PullConfig" and config.pull_m == 0.25


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("policy=no_such_policy", "unknown policy 'no_such_policy'; known policies: "),
        ("primitives.pick_place.pul_m=3", "'pul_m' is not a field of primitives.pick_place"),
        ("primitives.pick_place.pull_m=abc",
         "primitives.pick_place.pull_m = 'abc' is not a number (in the override primitives.pick_place.pull_m=abc)"),
        ("seeed=3", "'seeed' is not a key of recipe 'config'"),
        ("policy=", "'policy=' names no policy; known policies: "),
        ("=3", "malformed override"),
    ],
)
def test_bad_overrides_give_one_line(recipes, override, expected):
    with pytest.raises(ConfigError) as caught:
        compose_recipe("config", [override])
    message = str(caught.value)
    assert expected in message, message
    assert "\n" not in message


def test_broken_recipe_file_gives_one_line(recipes):
    (recipes / "recipes" / "broken.yaml").write_text("defaults: [sim: {\n")
    with pytest.raises(ConfigError, match=r"recipes/broken.yaml, line 2 is not valid YAML") as caught:
        compose_recipe("broken", [])
    assert "\n" not in str(caught.value)


def test_plugin_yaml_groups_join_the_search_path(recipes):
    cfg = compose_recipe("config", ["policy=tuned"])
    assert cfg.policy.name == "test_policy"


def test_unknown_policy_lists_known_ones(recipes):
    with pytest.raises(ConfigError, match="test_policy"):
        compose_recipe("config", ["policy=no_such_policy"])


def test_misspelt_field_lists_the_fields(recipes):
    with pytest.raises(ConfigError, match="its fields: pull_m, label"):
        compose_recipe("config", ["primitives.pick_place.pul_m=3"])


def test_every_registered_component_is_selectable(recipes):
    register_configs()
    for kind in (ComponentKind.SIMULATOR, ComponentKind.POLICY, ComponentKind.TASK_SAMPLER):
        for name in registry.components(kind):
            cfg = compose_recipe("config", [f"{kind.group}={name}"])
            assert cfg[kind.group]["name"] == name


def test_run_writes_the_run_directory(recipes, capsys):
    assert main(["run", "seed=5", "primitives.pick_place.pull_m=0.2"]) == 0
    run = recipes / "out" / "run"
    summary = json.loads((run / "metrics.json").read_text())
    assert len(summary["episodes"]) == 2
    assert all(len(e["per_step"]) == 2 for e in summary["episodes"])
    provenance = json.loads((run / "run.json").read_text())
    assert provenance["seed"] == 5 and provenance["versions"]["garmentfw"]
    assert "pull_m: 0.2" in (run / "config.yaml").read_text()
    assert len(list((run / "snapshots").glob("*.png"))) == 4
    assert "run directory:" in capsys.readouterr().out


def test_same_seed_same_run(recipes):
    results = []
    for _ in range(2):
        assert main(["run", "seed=7", "metrics=[unfold]"]) == 0
        summary = json.loads((recipes / "out" / "run" / "metrics.json").read_text())
        for episode in summary["episodes"]:
            episode.pop("wall_time_s")
        results.append(summary)
    assert results[0] == results[1]
    assert results[0]["final"]["coverage"]["n"] == 2


def test_multirun_sweeps_seeds_with_joblib(recipes):
    code = main(["run", "-m", "seed=0,1", "episodes=1", "hydra/launcher=joblib",
                 "hydra.launcher.n_jobs=2"])
    assert code == 0
    sweep = recipes / "out" / "sweep"
    seeds = sorted(json.loads((sweep / d / "run.json").read_text())["seed"] for d in ("0", "1"))
    assert seeds == [0, 1]
