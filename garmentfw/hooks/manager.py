"""Loading plugins: built-ins first, then every ``garmentfw`` entry point.

Set ``GARMENTFW_DISABLE_PLUGIN_AUTOLOAD=1`` to load only the built-in components (external plugins
can still be added with :func:`plugin_manager().register`).
"""

from __future__ import annotations

import functools
import importlib.metadata
import importlib.util
import os
import pkgutil
import types
from typing import Any

import pluggy

from garmentfw.errors import PluginLoadError
from garmentfw.hooks import hookspecs

DISABLE_AUTOLOAD = "GARMENTFW_DISABLE_PLUGIN_AUTOLOAD"


def autoload_disabled() -> bool:
    """True when the environment turns external plugin autoloading off."""
    return os.environ.get(DISABLE_AUTOLOAD, "").strip().lower() not in ("", "0", "false", "no")


def builtin_modules() -> list[str]:
    """Modules of ``garmentfw.builtin``: the core's own components, registered like plugins."""
    spec = importlib.util.find_spec("garmentfw.builtin")  # loaded by name, like any plugin
    assert spec is not None and spec.submodule_search_locations is not None
    return sorted(f"garmentfw.builtin.{m.name}"
                  for m in pkgutil.iter_modules(spec.submodule_search_locations))


# id(plugin) -> (plugin, (distribution, version)); the plugin is kept so that its id is not
# reused by another object while the entry stands.
_DISTRIBUTIONS: dict[int, tuple[Any, tuple[str, str]]] = {}


def _load_entry_points(manager: pluggy.PluginManager) -> None:
    """Register every ``garmentfw`` entry point; a broken one fails naming its distribution."""
    for dist in importlib.metadata.distributions():
        for entry in dist.entry_points:
            if entry.group != hookspecs.PROJECT or manager.has_plugin(entry.name):
                continue
            name = dist.metadata["name"]
            try:
                plugin = entry.load()
            except Exception as error:
                raise PluginLoadError(
                    f"plugin '{entry.name}' of '{name}' failed to import ({type(error).__name__}:"
                    f" {error}); reinstall or uninstall it, or set {DISABLE_AUTOLOAD}=1"
                ) from error
            manager.register(plugin, name=entry.name)
            _DISTRIBUTIONS[id(plugin)] = (plugin, (name, dist.version))


@functools.cache
def plugin_manager() -> pluggy.PluginManager:
    """The process-wide plugin manager, loaded on first use."""
    manager = pluggy.PluginManager(hookspecs.PROJECT)
    manager.add_hookspecs(hookspecs)
    for name in builtin_modules():
        manager.register(importlib.import_module(name), name=name)
    if not autoload_disabled():
        _load_entry_points(manager)
    manager.check_pending()
    return manager


UNKNOWN_VERSION = "unknown"
"""Version of a plugin registered by hand from a module that no installed distribution holds."""


def distribution_of(plugin: Any) -> tuple[str, str]:
    """(distribution name, version) of a registered plugin object.

    Entry-point plugins carry their distribution; the built-ins are the core's; a plugin
    registered by hand (:func:`plugin_manager().register`) is looked up by the top-level package
    of its module, e.g. ``("garmentfw-sapien-cloth", "0.1.0")``, or named by that package with
    version :data:`UNKNOWN_VERSION` when no installed distribution holds it (a script, a test).
    """
    known = _DISTRIBUTIONS.get(id(plugin))
    if known is not None and known[0] is plugin:
        return known[1]
    module = plugin.__name__ if isinstance(plugin, types.ModuleType) else (
        getattr(plugin, "__module__", None) or type(plugin).__module__)
    package = module.partition(".")[0]
    if package == hookspecs.PROJECT:
        return hookspecs.PROJECT, importlib.metadata.version(hookspecs.PROJECT)
    names = _packages_distributions().get(package, [])
    if not names:
        return package, UNKNOWN_VERSION
    return names[0], importlib.metadata.version(names[0])


@functools.cache
def _packages_distributions() -> dict[str, list[str]]:
    """Top-level import package -> installed distributions (slow: read once)."""
    return dict(importlib.metadata.packages_distributions())


def plugin_distributions() -> dict[str, str]:
    """Distribution name -> version of every loaded plugin (the core's built-ins included).

    This is what a run records: pluggy's ``list_plugin_distinfo()`` knows only the plugins it
    loaded itself, and garmentfw registers every plugin by hand.
    """
    found = dict(distribution_of(plugin) for plugin in plugin_manager().get_plugins())
    return dict(sorted(found.items()))


def reset() -> None:
    """Forget the loaded plugins (tests, or after installing a plugin in-process)."""
    plugin_manager.cache_clear()  # the registry's tables belong to the manager, so they go too
    _DISTRIBUTIONS.clear()
    _packages_distributions.cache_clear()
