"""Plugins found through real entry points (dist-info folders on sys.path) and the registry."""

import sys
import textwrap

import pytest

from garmentfw import registry
from garmentfw.errors import PluginConflictError, PluginLoadError, UnknownComponentError
from garmentfw.hooks import manager
from garmentfw.registry import ComponentKind

PLUGIN = textwrap.dedent('''
    from garmentfw.hooks import hookimpl
    from garmentfw.registry import ComponentFactory

    @hookimpl
    def garmentfw_register_policies():
        return {"{name}": ComponentFactory(target="json:loads", summary="from {dist}")}
''')


def _distribution(site, dist, module, name):
    info = site / f"{dist.replace('-', '_')}-1.2.3.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 1.2.3\n")
    (info / "entry_points.txt").write_text(f"[garmentfw]\n{module} = {module}\n")
    (site / f"{module}.py").write_text(PLUGIN.replace("{name}", name).replace("{dist}", dist))


@pytest.fixture
def site(tmp_path, monkeypatch):
    """A folder on sys.path for the tests' distributions; they load by entry point (autoload on)."""
    monkeypatch.delenv("GARMENTFW_DISABLE_PLUGIN_AUTOLOAD", raising=False)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path
    for module in [m for m in sys.modules if m.startswith("gfw_test_")]:
        del sys.modules[module]


def test_entry_point_plugin_registers_with_its_distribution(site):
    _distribution(site, "acme-policies", "gfw_test_acme", "acme")
    manager.reset()
    entry = registry.get(ComponentKind.POLICY, "acme")
    assert (entry.distribution, entry.version) == ("acme-policies", "1.2.3")
    assert entry.factory.load()("[1, 2]") == [1, 2]  # lazy target resolved on build


def test_same_name_from_two_distributions_names_both(site):
    _distribution(site, "acme-policies", "gfw_test_acme", "twin")
    _distribution(site, "other-lab", "gfw_test_other", "twin")
    manager.reset()
    with pytest.raises(PluginConflictError) as caught:
        registry.components(ComponentKind.POLICY)
    assert "acme-policies" in str(caught.value) and "other-lab" in str(caught.value)


def test_unknown_name_lists_known(site):
    _distribution(site, "acme-policies", "gfw_test_acme", "acme")
    manager.reset()
    with pytest.raises(UnknownComponentError) as caught:
        registry.get(ComponentKind.POLICY, "nope")
    message = str(caught.value)
    assert "unknown policy 'nope'" in message and "acme" in message and "\n" not in message


def test_broken_plugin_fails_in_one_line_naming_it(site):
    _distribution(site, "broken-lab", "gfw_test_broken", "broken")
    (site / "gfw_test_broken.py").write_text("import no_such_module_anywhere\n")
    manager.reset()
    with pytest.raises(PluginLoadError) as caught:
        registry.components(ComponentKind.POLICY)
    message = str(caught.value)
    assert "'broken-lab'" in message and "no_such_module_anywhere" in message
    assert manager.DISABLE_AUTOLOAD in message and "\n" not in message


def test_kill_switch_keeps_builtins_only(site, monkeypatch):
    _distribution(site, "acme-policies", "gfw_test_acme", "acme")
    monkeypatch.setenv(manager.DISABLE_AUTOLOAD, "1")
    manager.reset()
    assert "acme" not in registry.components(ComponentKind.POLICY)
    assert "fake" in registry.components(ComponentKind.SIMULATOR)  # built-ins still load


def test_builtins_register_through_the_hooks():
    names = [name for name, _ in manager.plugin_manager().list_name_plugin()]
    assert "garmentfw.builtin.fake" in names
    assert registry.get(ComponentKind.SIMULATOR, "fake").distribution == "garmentfw"
