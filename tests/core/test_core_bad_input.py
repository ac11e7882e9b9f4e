"""Bad input gets one line on stderr and exit code 2, before any episode runs, writing nothing.

Every case runs the real CLI entry (``garmentfw.cli.main:main``) in this process, with the fake
simulator where a run needs one; SAPIEN's fields fail while the recipe is composed, so no SAPIEN
episode runs.
"""

import dataclasses
import json
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from garmentfw import registry
from garmentfw.cli.main import main
from garmentfw.config import component_config
from garmentfw.errors import ConfigError, SimulationError
from garmentfw.hooks import hookimpl, manager
from garmentfw.registry import ComponentFactory, ComponentKind
from garmentfw.rollout.rundir import check_run_dir, read_status
from garmentfw.testing.fake_sim import FakeSimulatorConfig
from garmentfw.validation import BOUNDS_KEY, Bounds, positive, validate

REPO = Path(__file__).resolve().parents[2]
FAKE = ["sim=fake", "task=fake", "policy=random", "reward=none", "recorder=none",
        "episodes=1", "max_steps=1", "snapshots=false"]


@pytest.fixture
def cli(tmp_path, monkeypatch, capsys):
    """Run ``garmentfw ARGS`` in-process from ``tmp_path``: (exit code, stderr lines)."""
    monkeypatch.delenv("GARMENTFW_RECIPES", raising=False)
    monkeypatch.chdir(tmp_path)

    def run(*args: str) -> tuple[int, list[str]]:
        capsys.readouterr()
        code = main(list(args))
        return code, capsys.readouterr().err.strip().splitlines()

    return run


def _one_line(lines: list[str], *expected: str) -> str:
    assert len(lines) == 1, lines
    for text in expected:
        assert text in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("seed=-5", "seed = -5 is out of range: must be >= 0"),
        ("episodes=-1", "episodes = -1 is out of range: must be >= 1"),
        ("episodes=0", "episodes = 0 is out of range: must be >= 1"),
        ("max_steps=0", "max_steps = 0 is out of range: must be >= 1"),
        ("max_steps=-3", "max_steps = -3 is out of range: must be >= 1"),
        ("sim.spacing_m=0", "sim.spacing_m = 0.0 is out of range: must be > 0 m"),
        ("sim.width_m=-0.5", "sim.width_m = -0.5 is out of range: must be > 0 m"),
        ("sim.image_size=-4", "sim.image_size = -4 is out of range: must be >= 1 pixels"),
        ("sim.grasp_radius_m=-1", "sim.grasp_radius_m = -1.0 is out of range: must be > 0 m"),
        ("sim.frame_interval_s=-1", "sim.frame_interval_s = -1.0 is out of range: must be > 0 s"),
        ("primitives.fling.lift_speed_m_s=0", "primitives.fling.lift_speed_m_s = 0.0 is out of range"),
        ("policy.fling_probability=1.5", "policy.fling_probability = 1.5 is out of range: must lie in [0, 1]"),
        ("metrics=[coverage,nope]", "unknown metric 'nope'"),
    ],
)
def test_out_of_range_value_is_one_line_before_anything_runs(cli, tmp_path, override, expected):
    code, err = cli("run", *FAKE, override, f"hydra.run.dir={tmp_path}/run")
    assert code == 2
    _one_line(err, expected)
    assert not (tmp_path / "run").exists()


KNOWN_AT_COMPOSITION = [
    (["task=crumpled", "task.category=hat"], "task.category = 'hat': unknown garment template 'hat'"),
    (["task=stored", "task.path=/no/such/tasks.npz"], "task.path = '/no/such/tasks.npz' is not a file"),
    (["task=stored", "task.category=hat"], "task.category = 'hat'"),
    (["train.data=[/no/such/run]"], "train.data: /no/such/run does not exist"),
    (["train.resume_from=/no/such/run"], "train.resume_from = '/no/such/run' is neither a checkpoint"),
    (["task=fake", "policy=random", "policy.transforms=nine"],
     "policy.transforms = 'nine': unknown transform set 'nine'; known: "),
]


@pytest.mark.parametrize(("overrides", "expected"), KNOWN_AT_COMPOSITION)
def test_names_and_paths_known_at_composition_fail_there(cli, tmp_path, overrides, expected):
    fake = [o for o in FAKE if not o.startswith("task=")]
    code, err = cli("run", *fake, *overrides, f"hydra.run.dir={tmp_path}/run")
    assert code == 2
    _one_line(err, expected)
    assert not (tmp_path / "run").exists()


SAPIEN_FIELDS = [
    ("sim.grasp_radius_m=-1", "sim.grasp_radius_m = -1.0 is out of range: must be > 0 m"),
    ("sim.table_width_m=-1", "sim.table_width_m = -1.0 is out of range: must be > 0 m"),
    ("sim.frame_interval_s=-1", "sim.frame_interval_s = -1.0 is out of range: must be > 0 s"),
    ("sim.settle_speed_m_s=-1", "sim.settle_speed_m_s = -1.0 is out of range: must be > 0 m/s"),
    ("sim.camera.height_m=-1", "sim.camera.height_m = -1.0 is out of range: must be > 0 m"),
    ("sim.arms.tool_length_m=-1", "sim.arms.tool_length_m = -1.0 is out of range: must be >= 0 m"),
    ("sim.solver_dt_s=-0.001", "sim.solver_dt_s = -0.001 is out of range: must be > 0 s"),
    ("sim.max_speed_m_s=-1", "sim.max_speed_m_s = -1.0 is out of range: must be > 0 m/s"),
    ("sim.reach_map_heights_m=[0.03,-0.1]", "sim.reach_map_heights_m = (0.03, -0.1) is out of range: each must be > 0 m"),
]


@pytest.mark.parametrize(("override", "expected"), SAPIEN_FIELDS)
def test_sapien_field_out_of_range_fails_while_composing(cli, tmp_path, override, expected):
    pytest.importorskip("garmentfw_sapien_cloth.config")
    code, err = cli("run", "sim=sapien_cloth", "task=fake", "recorder=none", override,
                    f"hydra.run.dir={tmp_path}/run")
    assert code == 2
    _one_line(err, expected)
    assert not (tmp_path / "run").exists()


def test_sapien_configs_check_themselves_when_built_directly():
    config = pytest.importorskip("garmentfw_sapien_cloth.config")
    with pytest.raises(ConfigError, match=r"CameraConfig.height_m = -1.0 is out of range: must be > 0 m"):
        config.CameraConfig(height_m=-1.0)
    with pytest.raises(ConfigError, match=r"SapienClothConfig.solver_dt_s = -0.001 is out of range"):
        config.SapienClothConfig(solver_dt_s=-0.001)
    assert config.SapienClothConfig(solver_dt_s=None).solver_dt_s is None  # unset optional: fine


def _configs() -> list[type]:
    found = {}
    for kind in ComponentKind:
        for entry in registry.components(kind).values():
            if entry.factory.config is not None:
                found[entry.factory.config.__qualname__] = entry.factory.config
    return list(found.values())


def _outside(bounds: Bounds) -> float:
    if bounds.low is not None:
        return bounds.low if bounds.low_open else bounds.low - 1
    assert bounds.high is not None
    return bounds.high if bounds.high_open else bounds.high + 1


def test_every_registered_config_has_valid_defaults_and_rejects_each_bounded_field():
    checked = 0
    for config_class in _configs():
        config_class()  # the defaults are within every range
        for f in dataclasses.fields(config_class):
            bounds = f.metadata.get(BOUNDS_KEY)
            if bounds is None:
                continue
            bad = _outside(bounds)
            default = getattr(config_class(), f.name)
            value = tuple(bad for _ in default) if isinstance(default, tuple) else bad
            with pytest.raises(ConfigError, match=rf"{config_class.__name__}\.{f.name} = .* out of range"):
                config_class(**{f.name: value})
            checked += 1
    assert checked >= 40  # core, fake and SAPIEN configs all declare their ranges


def test_component_config_names_the_recipe_path_of_a_nested_field():
    pytest.importorskip("garmentfw_sapien_cloth.config")
    node = {"name": "sapien_cloth", "view_camera": {"width": 0}}
    with pytest.raises(ConfigError, match=r"^sim\.view_camera\.width = 0 is out of range: must be >= 1 pixels$"):
        component_config(ComponentKind.SIMULATOR, node)


def test_fake_sim_spacing_zero_no_longer_divides_by_zero():
    with pytest.raises(ConfigError, match=r"spacing_m = 0\.0 is out of range: must be > 0 m"):
        FakeSimulatorConfig(spacing_m=0.0)
    with pytest.raises(ConfigError, match=r"image_size = 2\.5 is not a whole number"):
        FakeSimulatorConfig(image_size=2.5)  # type: ignore[arg-type]


@dataclass
class ReachConfig:
    """A third-party policy's config, checked with the core's helper."""

    reach_m: float = field(default=0.5, metadata=positive("m"))
    """Reach, metres."""

    def __post_init__(self) -> None:
        validate(self)


class DivergingPolicy:
    """Fails on its first action, as a diverging simulation would mid-run."""

    def __init__(self, config: ReachConfig) -> None:
        self.config = config

    def reset(self, *, seed: int) -> None:
        del seed

    def act(self, observation: object) -> None:
        raise SimulationError("the cloth diverged (test policy)")


def diverging_simulator(config: object = None) -> object:
    """The fake simulator, whose cloth diverges during the second move of each episode."""
    from garmentfw.testing import FakeSimulator

    class Diverging(FakeSimulator):
        def reset(self, task):  # type: ignore[no-untyped-def]
            self.moves = 0
            return super().reset(task)

        def move(self, *args, **kwargs):  # type: ignore[no-untyped-def]
            self.moves += 1
            if self.moves == 2:
                raise SimulationError("cloth simulation of the test task diverged (test simulator)")
            return super().move(*args, **kwargs)

    return Diverging(config)


class ThirdParty:
    """An in-process plugin registering :class:`DivergingPolicy` and a diverging simulator."""

    @hookimpl
    def garmentfw_register_policies(self) -> dict[str, ComponentFactory]:
        return {"diverging": ComponentFactory(target=DivergingPolicy, config=ReachConfig)}

    @hookimpl
    def garmentfw_register_simulators(self) -> dict[str, ComponentFactory]:
        from garmentfw.testing.fake_sim import FakeSimulatorConfig

        return {"diverging_fake": ComponentFactory(target=diverging_simulator, config=FakeSimulatorConfig)}


@pytest.fixture
def third_party():
    manager.plugin_manager().register(ThirdParty(), name="gfw_tests_bad_input")
    registry.reset()
    return "diverging"


def test_third_party_config_uses_the_same_helper(cli, tmp_path, third_party):
    code, err = cli("run", *FAKE, f"policy={third_party}", "policy.reach_m=-1",
                    f"hydra.run.dir={tmp_path}/run")
    assert code == 2
    _one_line(err, "policy.reach_m = -1.0 is out of range: must be > 0 m")
    assert not (tmp_path / "run").exists()
    with pytest.raises(ConfigError, match=r"ReachConfig.reach_m = 0.0 is out of range"):
        ReachConfig(reach_m=0.0)


def test_failed_run_says_so_in_run_json(cli, tmp_path, third_party):
    run = tmp_path / "run"
    code, err = cli("run", *FAKE, f"policy={third_party}", f"hydra.run.dir={run}")
    assert code == 2
    _one_line(err, "the cloth diverged (test policy)")
    record = json.loads((run / "run.json").read_text())
    assert (record["status"], record["error"]) == ("failed", "the cloth diverged (test policy)")
    assert read_status(run) == "failed"
    assert not (run / "metrics.json").exists()


def test_on_diverge_stop_ends_the_episode_where_it_was_and_the_run_goes_on(cli, tmp_path, third_party):
    base = [*FAKE, "sim=diverging_fake", "episodes=2", "max_steps=3", "recorder=mcap"]
    code, err = cli("run", *base, f"hydra.run.dir={tmp_path}/strict")
    assert code == 2
    _one_line(err, "diverged (test simulator)")
    code, err = cli("run", *base, "on_diverge=stop", f"hydra.run.dir={tmp_path}/lenient")
    assert code == 0, err
    episodes = json.loads((tmp_path / "lenient" / "metrics.json").read_text())["episodes"]
    assert len(episodes) == 2
    for episode in episodes:
        assert episode["stopped"].startswith("diverged: cloth simulation") and episode["steps"] >= 0
    from garmentfw.record import iter_episodes

    recorded = list(iter_episodes(tmp_path / "lenient", frames=False))
    assert [len(e.steps) for e in recorded] == [e["steps"] for e in episodes]
    code, err = cli("run", *base, "on_diverge=maybe", f"hydra.run.dir={tmp_path}/bad")
    assert code == 2
    _one_line(err, "on_diverge = 'maybe' is not one of error, stop")
    assert not (tmp_path / "bad").exists()


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("episodes=many", "episodes = 'many' is not an integer (in the override episodes=many)"),
        ("sim.spacing_m=wide", "sim.spacing_m = 'wide' is not a number (in the override sim.spacing_m=wide)"),
        ("primitives.fling.on_unreachable=maybe", "primitives.fling.on_unreachable = 'maybe' is not one of error, flag"),
    ],
)
def test_wrong_type_override_names_field_and_type(cli, tmp_path, override, expected):
    code, err = cli("run", *FAKE, override, f"hydra.run.dir={tmp_path}/run")
    assert code == 2
    _one_line(err, expected)
    assert not (tmp_path / "run").exists()


RECIPE_FILE = """\
defaults:
  - garmentfw_run_schema
  - sim: fake
  - task: fake
  - policy: random
  - reward: none
  - recorder: none
  - primitive@primitives.fling: fling
  - primitive@primitives.pick_place: pick_place
  - _self_
episodes: {episodes}
max_steps: 1
snapshots: false
metrics: [coverage]
"""


def test_recipe_given_as_a_yaml_path_runs(cli, tmp_path):
    recipe = tmp_path / "mine" / "quick.yaml"
    recipe.parent.mkdir()
    recipe.write_text(RECIPE_FILE.format(episodes=2))
    code, err = cli("run", "--recipe", str(recipe), f"hydra.run.dir={tmp_path}/run")
    assert code == 0, err
    summary = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert len(summary["episodes"]) == 2  # the file's value
    assert read_status(tmp_path / "run") == "finished"


def test_wrong_type_in_a_yaml_recipe_names_field_and_file(cli, tmp_path):
    recipe = tmp_path / "many.yaml"
    recipe.write_text(RECIPE_FILE.format(episodes='"many"'))
    code, err = cli("run", "--recipe", str(recipe), f"hydra.run.dir={tmp_path}/run")
    assert code == 2
    _one_line(err, "episodes = 'many' is not an integer", f"(in recipe file {recipe})")
    assert not (tmp_path / "run").exists()


def test_missing_recipe_file_is_one_line(cli, tmp_path):
    code, err = cli("run", "--recipe", str(tmp_path / "nope.yaml"))
    assert code == 2
    _one_line(err, f"recipe file {tmp_path / 'nope.yaml'} not found")


def test_group_yaml_syntax_error_names_that_file_and_line(cli, tmp_path, monkeypatch):
    recipes = tmp_path / "recipes"
    shutil.copytree(REPO / "recipes", recipes)
    broken = recipes / "reward" / "broken.yaml"
    broken.parent.mkdir(exist_ok=True)
    broken.write_text("name: none\nweights: [1, 2\n")
    monkeypatch.setenv("GARMENTFW_RECIPES", str(recipes))
    code, err = cli("run", *FAKE, f"hydra.run.dir={tmp_path}/run")
    assert code == 0, err  # a broken group file that is not selected does not matter
    code, err = cli("run", *FAKE, "reward=broken", f"hydra.run.dir={tmp_path}/run2")
    assert code == 2
    line = _one_line(err, f"{broken}, line 3 is not valid YAML")
    assert "recipe 'config'" not in line
    assert not (tmp_path / "run2").exists()


@pytest.mark.parametrize("where", ["under_file", "proc"])
def test_unwritable_run_directory_is_one_line(cli, tmp_path, where):
    (tmp_path / "plain").write_text("a file")
    run = tmp_path / "plain" / "run" if where == "under_file" else Path("/proc/garmentfw-run")
    expected = "is a file, not a folder" if where == "under_file" else "no folder can be created in /proc"
    code, err = cli("run", *FAKE, f"hydra.run.dir={run}")
    assert code == 2
    _one_line(err, f"cannot write the run directory {run}", expected, "hydra.run.dir=")
    assert (tmp_path / "plain").read_text() == "a file"


def test_unwritable_sweep_directory_is_one_line(cli, tmp_path):
    (tmp_path / "plain").write_text("a file")
    code, err = cli("run", "-m", *FAKE, "seed=0,1", f"hydra.sweep.dir={tmp_path}/plain/sweep")
    assert code == 2
    _one_line(err, "is a file, not a folder", "hydra.sweep.dir=")


def test_every_sweep_value_is_checked_before_the_first_job(cli, tmp_path):
    code, err = cli("run", "-m", *FAKE, "seed=0,-1", f"hydra.sweep.dir={tmp_path}/sweep")
    assert code == 2
    _one_line(err, "seed = -1 is out of range: must be >= 0")
    assert not (tmp_path / "sweep").exists()


def test_file_named_episodes_in_the_run_directory_is_one_line(cli, tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "episodes").write_text("not a folder")
    code, err = cli("run", *FAKE, f"hydra.run.dir={run}")
    assert code == 2
    _one_line(err, f"{run / 'episodes'} exists and is not a folder")
    assert sorted(p.name for p in run.iterdir()) == ["episodes"]  # nothing else written
    (run / "episodes").unlink()
    (run / "snapshots").write_text("")
    with pytest.raises(ConfigError, match="snapshots exists and is not a folder"):
        check_run_dir(run)


@pytest.mark.parametrize("where", ["under_file", "proc"])
def test_export_to_an_unwritable_root_is_one_line(cli, tmp_path, where):
    (tmp_path / "plain").write_text("a file")
    (tmp_path / "source").mkdir()
    out = tmp_path / "plain" / "out" if where == "under_file" else Path("/proc/garmentfw-out")
    code, err = cli("export", "lerobot", str(tmp_path / "source"), str(out), "--repo-id", "me/set")
    assert code == 2
    _one_line(err, f"cannot write the dataset folder OUT_ROOT/REPO_ID {out / 'me' / 'set'}")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plain", "source"]


@pytest.mark.parametrize("where", ["under_file", "proc"])
def test_recover_to_an_unwritable_path_is_one_line(cli, tmp_path, where):
    (tmp_path / "plain").write_text("a file")
    source = tmp_path / "in.mcap"
    source.write_bytes(b"\x89MCAP0\r\n")  # never read: the output is checked first
    out = tmp_path / "plain" / "out.mcap" if where == "under_file" else Path("/proc/out.mcap")
    code, err = cli("inspect", "--recover", str(source), str(out))
    assert code == 2
    _one_line(err, "cannot write the folder of OUT", "choose another OUT path")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.mcap", "plain"]


def test_an_enum_field_takes_its_value_in_an_override():
    from garmentfw.config import build
    from garmentfw.config.recipes import compose_recipe
    from garmentfw.primitives import OnUnreachable

    cfg = compose_recipe("config", [*FAKE, "primitives.fling.on_unreachable=error"])
    assert build(ComponentKind.PRIMITIVE, cfg.primitives.fling).config.on_unreachable is OnUnreachable.ERROR
    saved = {"name": "fling", "on_unreachable": "FLAG"}  # as a run's config.yaml holds it
    assert build(ComponentKind.PRIMITIVE, saved).config.on_unreachable is OnUnreachable.FLAG
