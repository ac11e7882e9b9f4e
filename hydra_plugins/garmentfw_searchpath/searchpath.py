"""Adds the YAML groups that garmentfw plugins declare to Hydra's search path."""

from __future__ import annotations

from hydra.core.config_search_path import ConfigSearchPath
from hydra.plugins.search_path_plugin import SearchPathPlugin


class GarmentfwSearchPathPlugin(SearchPathPlugin):
    """Appends every path returned by the ``garmentfw_recipe_search_paths`` hook."""

    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        """Append plugin recipe paths (``pkg://...`` or ``file://...``)."""
        from garmentfw.hooks.manager import plugin_manager

        for paths in plugin_manager().hook.garmentfw_recipe_search_paths():
            for path in paths or ():
                search_path.append(provider="garmentfw-plugin", path=path)
