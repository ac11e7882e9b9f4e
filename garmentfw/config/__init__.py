"""Configuration: the run schema and the registry -> Hydra ConfigStore bridge."""

from garmentfw.config.schema import RunConfig
from garmentfw.config.store import SCHEMA_NAME, build, component_config, component_node, register_configs

__all__ = ["SCHEMA_NAME", "RunConfig", "build", "component_config", "component_node", "register_configs"]
