"""Feeds Hydra's ConfigStore from the registry: every component is selectable by name.

A component ``name`` of kind ``kind`` becomes the option ``<kind.group>/<name>``, a structured
node with a ``name`` field plus every field of its config dataclass, so ``policy=<name>`` selects
it and ``policy.<field>=value`` is validated against its dataclass.
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from collections.abc import Mapping
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf

from garmentfw import registry
from garmentfw.config.schema import RunConfig
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind, Registered
from garmentfw.validation import validate_values

__all__ = ["SCHEMA_NAME", "component_config", "component_node", "node_class", "register_configs"]

SCHEMA_NAME = "garmentfw_run_schema"
SELECTABLE = tuple(k for k in ComponentKind if k is not ComponentKind.BENCHMARK)


@functools.cache
def node_class(entry: Registered) -> type:
    """A dataclass with ``name`` plus the fields of the component's config dataclass."""
    fields: list[tuple[str, Any, Any]] = [("name", str, dataclasses.field(default=entry.name))]
    config = entry.factory.config
    if config is not None:
        hints = typing.get_type_hints(config)
        for f in dataclasses.fields(config):
            if f.name == "name":
                raise ConfigError(f"config of {entry.kind.singular} '{entry.name}' may not have a field 'name'")
            if f.default_factory is not dataclasses.MISSING:
                spec = dataclasses.field(default_factory=f.default_factory)
            else:
                spec = dataclasses.field(default=f.default)
            fields.append((f.name, hints[f.name], spec))
    title = "".join(part.title() for part in f"{entry.kind.group}_{entry.name}".split("_"))
    return dataclasses.make_dataclass(f"{title}Node", fields)


def register_configs(store: ConfigStore | None = None) -> None:
    """Store the run schema and one node per registered component."""
    store = store or ConfigStore.instance()
    store.store(name=SCHEMA_NAME, node=RunConfig)
    for kind in SELECTABLE:
        for name, entry in registry.components(kind).items():
            store.store(group=kind.group, name=name, node=node_class(entry))


def component_config(
    kind: ComponentKind, node: DictConfig | dict[str, Any], *, path: str = ""
) -> tuple[Registered, Any]:
    """The registered component a config node names, and its config dataclass instance.

    Args:
        kind: The component kind the node selects.
        node: The node: ``name`` plus field values.
        path: Where the node sits in the recipe (``sim``, ``primitives.fling``), named in
            messages; empty: the kind's group.

    Raises:
        ConfigError: The node names no component, names a field its config does not have, or
            a field is out of its declared range.
        UnknownComponentError: No plugin registers the named component.

    """
    raw = OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node
    data = {str(k): v for k, v in dict(raw).items()} if isinstance(raw, dict) else {}
    if "name" not in data:
        raise ConfigError(f"the {kind.group} config must name a component ({kind.group}=<name>)")
    entry = registry.get(kind, str(data.pop("name")))
    config_class = entry.factory.config
    if config_class is None:
        if data:
            raise ConfigError(f"{kind.singular} '{entry.name}' takes no fields, got: {', '.join(data)}")
        return entry, None
    known = [f.name for f in dataclasses.fields(config_class)]
    unknown = [k for k in data if k not in known]
    if unknown:
        where = f" (at {path})" if path else ""
        raise ConfigError(f"'{unknown[0]}' is not a field of {kind.singular} '{entry.name}'{where}; "
                          f"its fields: {', '.join(known)}")
    merged = OmegaConf.merge(OmegaConf.structured(config_class), data)
    # Checked here, before the dataclasses are built, so that a nested field is named by its
    # whole path (sim.camera.height_m); their __post_init__ checks again, without the path.
    values = OmegaConf.to_container(merged, resolve=True)
    fields = {str(k): v for k, v in values.items()} if isinstance(values, dict) else {}
    validate_values(config_class, fields, path=path or kind.group)
    return entry, OmegaConf.to_object(merged)


def build(kind: ComponentKind, node: DictConfig | dict[str, Any]) -> Any:
    """Build the component a config node names."""
    entry, config = component_config(kind, node)
    return entry.factory.build(config)


def component_node(value: Any, default: str) -> dict[str, Any]:
    """A component node (``name`` and fields) of a config value.

    None gives ``default``'s node, a string the node of that name, a mapping itself.
    """
    if value is None:
        return {"name": default}
    return {str(k): v for k, v in value.items()} if isinstance(value, Mapping) else {"name": str(value)}
