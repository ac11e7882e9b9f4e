"""Plugin hooks (pluggy) and the plugin manager."""

from garmentfw.hooks.hookspecs import hookimpl, hookspec
from garmentfw.hooks.manager import DISABLE_AUTOLOAD, plugin_manager

__all__ = ["DISABLE_AUTOLOAD", "hookimpl", "hookspec", "plugin_manager"]
