"""Provenance: every loaded plugin's distribution and version in run.json and the MCAP metadata."""

from __future__ import annotations

import importlib.metadata
import json
import sys
import textwrap

import pytest

from garmentfw.cli.main import main
from garmentfw.hooks import manager
from garmentfw.record.reader import read_episode
from garmentfw.rollout.provenance import LIBRARIES, versions

PLUGIN = textwrap.dedent('''
    from garmentfw.hooks import hookimpl

    @hookimpl
    def garmentfw_register_policies():
        return {}
''')


def _distribution(site, dist, module, *, entry_point=True):
    """An installed distribution ``dist`` 4.5.6 holding ``module`` (a plugin)."""
    info = site / f"{dist.replace('-', '_')}-4.5.6.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 4.5.6\n")
    (info / "top_level.txt").write_text(f"{module}\n")
    if entry_point:
        (info / "entry_points.txt").write_text(f"[garmentfw]\n{module} = {module}\n")
    (site / f"{module}.py").write_text(PLUGIN)


@pytest.fixture
def site(tmp_path, monkeypatch):
    """A folder on sys.path for the tests' distributions; they load by entry point (autoload on)."""
    monkeypatch.delenv("GARMENTFW_DISABLE_PLUGIN_AUTOLOAD", raising=False)
    monkeypatch.syspath_prepend(str(tmp_path / "site"))
    (tmp_path / "site").mkdir()
    yield tmp_path / "site"
    for module in [m for m in sys.modules if m.startswith("gfw_prov_")]:
        del sys.modules[module]


def test_versions_name_every_loaded_plugin_distribution(site):
    _distribution(site, "acme-lab", "gfw_prov_acme")
    manager.reset()
    found = versions()
    assert found["acme-lab"] == "4.5.6"  # an entry-point plugin
    assert found["garmentfw"] == importlib.metadata.version("garmentfw")
    if "garmentfw-sapien-cloth" in manager.plugin_distributions():  # installed with the core
        assert found["garmentfw-sapien-cloth"] == importlib.metadata.version("garmentfw-sapien-cloth")
    assert {"numpy", "mcap"} <= set(found) <= {"garmentfw", *LIBRARIES, *manager.plugin_distributions()}
    assert list(found) == sorted(found)


def test_a_plugin_registered_by_hand_is_found_by_its_package(site):
    _distribution(site, "hand-lab", "gfw_prov_hand", entry_point=False)
    manager.reset()
    assert "hand-lab" not in versions()
    import gfw_prov_hand

    manager.plugin_manager().register(gfw_prov_hand)
    assert versions()["hand-lab"] == "4.5.6"
    script = type("ScriptPlugin", (), {"__module__": "gfw_prov_nowhere"})()
    manager.plugin_manager().register(script)  # a module no distribution holds
    assert manager.distribution_of(script) == ("gfw_prov_nowhere", manager.UNKNOWN_VERSION)


def test_autoload_off_records_the_core_only(site, monkeypatch):
    _distribution(site, "acme-lab", "gfw_prov_acme")
    monkeypatch.setenv(manager.DISABLE_AUTOLOAD, "1")
    manager.reset()
    assert manager.plugin_distributions() == {"garmentfw": importlib.metadata.version("garmentfw")}
    assert "acme-lab" not in versions() and "garmentfw-sapien-cloth" not in versions()


def test_run_json_and_the_episode_metadata_record_them(site, tmp_path, monkeypatch):
    _distribution(site, "acme-lab", "gfw_prov_acme")
    manager.reset()
    monkeypatch.chdir(tmp_path)
    run = tmp_path / "run"
    argv = ["run", "sim=fake", "task=fake", "episodes=1", "max_steps=1", "snapshots=false",
            f"hydra.run.dir={run}"]
    assert main(argv) == 0
    recorded = json.loads((run / "run.json").read_text())["versions"]
    assert recorded["acme-lab"] == "4.5.6"
    assert recorded["garmentfw-sapien-cloth"] == importlib.metadata.version("garmentfw-sapien-cloth")
    (episode,) = sorted((run / "episodes").glob("*.mcap"))
    assert dict(read_episode(episode).meta.versions) == recorded


def test_an_entry_recorded_for_one_plugin_never_names_another_with_its_id():
    manager.reset()
    stranger = type("ScriptPlugin", (), {"__module__": "gfw_prov_nowhere"})()
    freed = object()  # stands for a plugin module freed after its entry was recorded
    manager._DISTRIBUTIONS[id(stranger)] = (freed, ("acme-lab", "4.5.6"))
    assert manager.distribution_of(stranger) == ("gfw_prov_nowhere", manager.UNKNOWN_VERSION)
    manager.reset()
    assert id(stranger) not in manager._DISTRIBUTIONS
