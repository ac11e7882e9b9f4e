"""The typed registry of components that plugins register through the hooks.

Unknown names fail with the list of known ones; a name registered by two distributions fails
with both named.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from garmentfw.errors import PluginConflictError, UnknownComponentError

__all__ = [
    "ComponentFactory",
    "ComponentKind",
    "Registered",
    "build",
    "components",
    "get",
]


class ComponentKind(enum.Enum):
    """Kinds of components; the value is (hook suffix, Hydra group, singular, plural)."""

    SIMULATOR = ("simulators", "sim", "simulator", "simulators")
    PRIMITIVE = ("primitives", "primitive", "primitive", "primitives")
    POLICY = ("policies", "policy", "policy", "policies")
    REWARD = ("rewards", "reward", "reward", "rewards")
    METRIC = ("metrics", "metric", "metric", "metrics")
    KEYPOINT_DETECTOR = ("keypoint_detectors", "keypoints", "keypoint detector", "keypoint detectors")
    FOLDER = ("folders", "folder", "folder", "folders")
    SINK = ("sinks", "recorder", "recorder", "recorders")
    GARMENT = ("garments", "garment", "garment template", "garment templates")
    TASK_SAMPLER = ("task_samplers", "task", "task sampler", "task samplers")
    BENCHMARK = ("benchmarks", "bench", "benchmark", "benchmarks")
    LEARNER = ("learners", "learner", "learner", "learners")

    @property
    def hook(self) -> str:
        """Name of the registration hook."""
        return f"garmentfw_register_{self.value[0]}"

    @property
    def group(self) -> str:
        """Hydra config group of this kind."""
        return self.value[1]

    @property
    def singular(self) -> str:
        """Human name of one component of this kind."""
        return self.value[2]

    @property
    def plural(self) -> str:
        """Human name of several components of this kind."""
        return self.value[3]


@dataclass(frozen=True)
class ComponentFactory:
    """A lazy recipe for a component.

    ``target`` is either a callable or an import path ``"package.module:attribute"`` resolved on
    first build, so that registering imports nothing heavy. The target is called with an instance
    of ``config`` (when given) and returns the component.
    """

    target: str | Callable[..., Any]
    """Callable, or ``"module:attribute"`` import path to one."""
    config: type | None = None
    """Config dataclass passed to the target; its fields become Hydra-overridable."""
    summary: str = ""
    """One line shown by ``garmentfw plugins``."""

    def load(self) -> Callable[..., Any]:
        """Import and return the target callable."""
        if callable(self.target):
            return self.target
        module_name, _, attribute = self.target.partition(":")
        target: Any = importlib.import_module(module_name)
        for part in attribute.split(".") if attribute else ():
            target = getattr(target, part)
        return target

    def build(self, config: Any = None) -> Any:
        """Create the component; ``config`` defaults to the config class's defaults."""
        if self.config is not None:
            return self.load()(config if config is not None else self.config())
        return self.load()()


@dataclass(frozen=True)
class Registered:
    """A component as registered: where it came from and how to build it."""

    kind: ComponentKind
    name: str
    factory: ComponentFactory
    distribution: str
    version: str


def _as_factory(value: Any) -> ComponentFactory:
    if isinstance(value, ComponentFactory):
        return value
    if isinstance(value, str) or callable(value):
        config = getattr(value, "config_class", None)
        is_class = isinstance(config, type) and dataclasses.is_dataclass(config)
        return ComponentFactory(target=value, config=config if is_class else None)
    raise TypeError(f"a factory must be a ComponentFactory, a callable or 'module:attr', got {value!r}")


def _table(kind: ComponentKind) -> Mapping[str, Registered]:
    from garmentfw.hooks import plugin_manager

    return _table_of(kind, plugin_manager())  # a new manager (hooks reset) is a new table


@functools.cache
def _table_of(kind: ComponentKind, manager: Any) -> Mapping[str, Registered]:
    from garmentfw.hooks.manager import distribution_of

    table: dict[str, Registered] = {}
    hook = getattr(manager.hook, kind.hook)
    for impl in hook.get_hookimpls():  # registration order
        result = impl.function()
        if not result:
            continue
        distribution, version = distribution_of(impl.plugin)
        for name, value in result.items():
            if name in table:
                other = table[name].distribution
                raise PluginConflictError(
                    f"{kind.singular} '{name}' is registered by both '{other}' and '{distribution}';"
                    f" uninstall one of them or rename the component"
                )
            table[name] = Registered(kind, name, _as_factory(value), distribution, version)
    return dict(sorted(table.items()))


def components(kind: ComponentKind) -> Mapping[str, Registered]:
    """Every registered component of ``kind``, by name."""
    return _table(kind)


def get(kind: ComponentKind, name: str) -> Registered:
    """The component ``name`` of ``kind``; unknown names list the known ones."""
    table = _table(kind)
    if name not in table:
        known = ", ".join(table) or "none"
        raise UnknownComponentError(
            f"unknown {kind.singular} '{name}'; known {kind.plural}: {known}"
            f" (install the plugin that provides it; `garmentfw plugins` lists what is installed)"
        )
    return table[name]


def build(kind: ComponentKind, name: str, config: Any = None) -> Any:
    """Build the component ``name`` of ``kind`` with a config instance (or its defaults)."""
    return get(kind, name).factory.build(config)


def reset() -> None:
    """Forget the cached tables (after a plugin was registered in-process)."""
    _table_of.cache_clear()
