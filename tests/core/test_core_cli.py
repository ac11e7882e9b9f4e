"""The installed `garmentfw` command, run as a user runs it."""

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent


def garmentfw(*args, env=None, cwd=None):
    environment = {**os.environ, **(env or {})}
    return subprocess.run([str(BIN / "garmentfw"), *args], capture_output=True, text=True,
                          env=environment, cwd=cwd, timeout=300)


def test_help_everywhere():
    top = garmentfw("--help")
    assert top.returncode == 0
    for command in ("run", "plugins", "recipes", "bench"):
        assert command in top.stdout
        sub = garmentfw(command, "--help")
        assert sub.returncode == 0 and "usage: garmentfw" in sub.stdout, command


def test_plugins_json_lists_components_by_kind():
    result = garmentfw("plugins", "--json")
    assert result.returncode == 0, result.stderr
    table = json.loads(result.stdout)
    assert {"sim", "policy", "primitive", "metric", "recorder", "task", "bench"} <= set(table)
    fake = next(e for e in table["sim"] if e["name"] == "fake")
    assert fake["distribution"] == "garmentfw" and fake["version"]


def test_unknown_policy_is_one_line_listing_known(tmp_path):
    result = garmentfw("run", "policy=no_such_policy", cwd=tmp_path)
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "unknown policy 'no_such_policy'; known policies:" in lines[0]
    assert not (tmp_path / "runs").exists()  # nothing half-written


def test_misspelt_field_is_one_line(tmp_path):
    result = garmentfw("run", "sim=fake", "sim.spacing_mm=0.1", cwd=tmp_path)
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "'spacing_mm' is not a field of sim 'fake'" in lines[0], result.stderr


def test_unknown_recipe_and_malformed_override(tmp_path):
    for args, expected in ((["--recipe", "nope"], "unknown recipe 'nope'"),
                           (["=3"], "malformed override")):
        result = garmentfw("run", *args, cwd=tmp_path)
        assert result.returncode != 0 and expected in result.stderr, result.stderr
        assert len(result.stderr.strip().splitlines()) == 1


def test_import_pulls_neither_torch_nor_sapien():
    code = ("import sys, garmentfw, garmentfw.types, garmentfw.registry, garmentfw.testing;"
            "from garmentfw import registry; from garmentfw.registry import ComponentKind;"
            "[registry.components(k) for k in ComponentKind];"
            "heavy = [m for m in ('torch', 'sapien', 'lerobot', 'numba') if m in sys.modules];"
            "print(','.join(heavy))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == ""


def test_cv2_is_the_headless_build():
    import importlib.metadata

    import cv2

    assert "GUI:" not in cv2.getBuildInformation() or "GTK" not in cv2.getBuildInformation()
    with pytest.raises(importlib.metadata.PackageNotFoundError):
        importlib.metadata.version("opencv-python")
    assert importlib.metadata.version("opencv-python-headless")
    with pytest.raises(cv2.error):
        cv2.namedWindow("headless")  # no GUI backend compiled in


EXAMPLE = REPO / "docs" / "examples" / "garmentfw-example-policy"


@pytest.fixture(scope="module")
def example_plugin():
    """Install the example third-party package into the venv (its entry point is all it has)."""
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
                    "-e", str(EXAMPLE)], check=True, capture_output=True, timeout=300)
    # This process already read site-packages: make the new entry point's module importable here
    # too, so in-process plugin loading in later tests sees a complete installation.
    if str(EXAMPLE) not in sys.path:
        sys.path.append(str(EXAMPLE))
    importlib.invalidate_caches()
    return "stretch_corner"


def test_third_party_policy_runs_without_core_change(example_plugin, tmp_path):
    autoload = {"GARMENTFW_DISABLE_PLUGIN_AUTOLOAD": ""}  # an installed package loads by its entry point
    listing = json.loads(garmentfw("plugins", "--json", env=autoload).stdout)
    entry = next(e for e in listing["policy"] if e["name"] == example_plugin)
    assert entry["distribution"] == "garmentfw-example-policy"
    result = garmentfw("run", f"policy={example_plugin}", "policy.pull_m=0.08", "sim=fake",
                       "task=fake", "recorder=none", "episodes=1", "max_steps=2",
                       f"hydra.run.dir={tmp_path}/run", cwd=tmp_path, env=autoload)
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert summary["episodes"][0]["primitives"] == ["pick_place", "pick_place"]
    assert "pull_m: 0.08" in (tmp_path / "run" / "config.yaml").read_text()


def test_kill_switch_hides_external_plugins(example_plugin):
    result = garmentfw("plugins", "--json", env={"GARMENTFW_DISABLE_PLUGIN_AUTOLOAD": "1"})
    names = [e["name"] for e in json.loads(result.stdout)["policy"]]
    assert example_plugin not in names
