"""Hydra discovers this package (namespace ``hydra_plugins``) and adds plugin recipe paths."""

from hydra_plugins.garmentfw_searchpath.searchpath import GarmentfwSearchPathPlugin

__all__ = ["GarmentfwSearchPathPlugin"]
