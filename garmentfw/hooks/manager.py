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

from garmentfw.hooks import hookspecs

DISABLE_AUTOLOAD = "GARMENTFW_DISABLE_PLUGIN_AUTOLOAD"


def autoload_disabled() -> bool:
    """True when the environment turns external plugin autoloading off."""
    return os.environ.get(DISABLE_AUTOLOAD, "").strip().lower() not in ("", "0", "false", "no")


def builtin_modules() -> list[str]:
    """Modules of ``garmentfw.builtin``: the core's own components, registered like plugins."""
    import garmentfw.builtin as builtin

    return sorted(f"{builtin.__name__}.{m.name}" for m in pkgutil.iter_modules(builtin.__path__))


@functools.cache
def plugin_manager() -> pluggy.PluginManager:
    """The process-wide plugin manager, loaded on first use."""
    manager = pluggy.PluginManager(hookspecs.PROJECT)
    manager.add_hookspecs(hookspecs)
    for name in builtin_modules():
        manager.register(importlib.import_module(name), name=name)
    if not autoload_disabled():
        manager.load_setuptools_entrypoints(hookspecs.PROJECT)
    manager.check_pending()
    return manager


def distribution_of(plugin: Any) -> tuple[str, str]:
    """(distribution name, version) of a registered plugin object."""
    manager = plugin_manager()
    for loaded, dist in manager.list_plugin_distinfo():
        if loaded is plugin:
            return dist.metadata["name"], dist.version
    return "garmentfw", importlib.metadata.version("garmentfw")


def reset() -> None:
    """Forget the loaded plugins (tests, or after installing a plugin in-process)."""
    plugin_manager.cache_clear()
    from garmentfw import registry

    registry.reset()
