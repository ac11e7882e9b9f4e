"""Checks of a composed recipe's values, run before anything is built.

The top-level keys are checked against :class:`~garmentfw.config.schema.RunConfig`'s declared
ranges, each selected component's fields against its config dataclass
(:mod:`garmentfw.validation`; a config may check more, e.g. that its checkpoint exists and
fits), each metric name against the registry, and the paths of ``train.data`` and
``train.resume_from``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from omegaconf import Container, DictConfig, OmegaConf

from garmentfw import registry
from garmentfw.config.schema import RunConfig
from garmentfw.config.store import component_config
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind
from garmentfw.validation import validate_values

__all__ = ["FINAL", "LATEST", "NONE", "check_recipe", "latest_checkpoint"]

NONE = "none"
"""The registered component of a kind that does nothing (``reward=none``, ``recorder=none``):
the one definition, used by the runner and the Gymnasium environment too."""
_SINGLE = {kind.group: kind for kind in ComponentKind}
"""Top-level keys that hold one component node (``sim``, ``policy``, ...)."""


LATEST, FINAL = "latest", "final"
"""Checkpoint folder names under a training run's ``checkpoints/`` (``garmentfw train``)."""


def latest_checkpoint(path: str | Path) -> Path:
    """A checkpoint folder, or a training run directory's ``checkpoints/latest``.

    Raises:
        ConfigError: Neither exists.

    """
    path = Path(path)
    for candidate in (path, path / "checkpoints" / LATEST):
        if (candidate / "checkpoint.json").is_file():
            return candidate
    raise ConfigError(f"train.resume_from = {str(path)!r} is neither a checkpoint folder nor a "
                      "training run directory with checkpoints/latest")


def check_recipe(cfg: DictConfig) -> None:
    """Check every value of a composed recipe that has a declared range or names a component.

    Raises:
        ConfigError: A value is out of range (``seed = -5 is out of range: must be >= 0``).
        UnknownComponentError: A metric names no registered metric.

    """
    names = [f.name for f in dataclasses.fields(RunConfig) if f.name in cfg]
    validate_values(RunConfig, {name: _plain(cfg[name]) for name in names})
    for key in names:
        node = cfg[key]
        if key in _SINGLE and isinstance(node, DictConfig) and node.get("name") not in (None, NONE):
            component_config(_SINGLE[key], node, path=key)
    for slot, node in (cfg.get("primitives") or {}).items():
        component_config(ComponentKind.PRIMITIVE, node, path=f"primitives.{slot}")
    for name in cfg.get("metrics") or ():
        registry.get(ComponentKind.METRIC, str(name))
    if isinstance(cfg.get("train"), DictConfig):
        _check_train(cfg.train)


def _check_train(node: DictConfig) -> None:
    """The paths ``train.data`` and ``train.resume_from`` name exist (what each holds is read later)."""
    for path in node.get("data") or ():
        if not Path(str(path)).exists():
            raise ConfigError(f"train.data: {path} does not exist; give recorded runs (MCAP run "
                              "directories, folders or files, or LeRobot datasets)")
    if node.get("resume_from"):
        latest_checkpoint(str(node.resume_from))


def _plain(value: Any) -> Any:
    return OmegaConf.to_container(value, resolve=True) if isinstance(value, Container) else value
