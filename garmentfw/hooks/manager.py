"""Loading plugins: built-ins first, then every ``garmentfw`` entry point.

Set ``GARMENTFW_DISABLE_PLUGIN_AUTOLOAD=1`` to load only the built-in components (external plugins
can still be added with :func:`plugin_manager().register`).
"""

from __future__ import annotations

import functools
import importlib.metadata
import os
import pkgutil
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
    import garmentfw.builtin as builtin

    return sorted(f"{builtin.__name__}.{m.name}" for m in pkgutil.iter_modules(builtin.__path__))


_DISTRIBUTIONS: dict[int, tuple[str, str]] = {}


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
            _DISTRIBUTIONS[id(plugin)] = (name, dist.version)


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


def distribution_of(plugin: Any) -> tuple[str, str]:
    """(distribution name, version) of a registered plugin object (the core's by default)."""
    return _DISTRIBUTIONS.get(id(plugin), ("garmentfw", importlib.metadata.version("garmentfw")))


def reset() -> None:
    """Forget the loaded plugins (tests, or after installing a plugin in-process)."""
    plugin_manager.cache_clear()
    from garmentfw import registry

    registry.reset()
