"""Where a value-map policy's checkpoint lies, and whether it fits the policy (no torch).

Run when the policy's config is made, that is when the recipe is composed, so that a missing,
unreadable or mismatched checkpoint fails in one line before a run directory exists. A
checkpoint fits when the run that trained it (``run.policy`` of its ``checkpoint.json``) used
a policy of the same config class and the same values of the fields that shape the network
(:attr:`garmentfw.valuemaps.ValueMapConfig.ARCHITECTURE`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from garmentfw.errors import ConfigError

if TYPE_CHECKING:
    from garmentfw.valuemaps.config import ValueMapConfig

__all__ = ["check_checkpoint", "checkpoint_path"]


def checkpoint_path(name: str, shipped: Path | None = None) -> Path:
    """A checkpoint folder: ``name`` itself when it exists, else the one shipped under ``shipped``.

    Raises:
        ConfigError: Neither exists.

    """
    path = Path(name).expanduser()
    if path.exists():
        return path
    if shipped is not None and (shipped / name).is_dir():
        return shipped / name
    names = (sorted(p.name for p in shipped.iterdir() if p.is_dir())
             if shipped is not None and shipped.is_dir() else [])
    raise ConfigError(f"policy.checkpoint = {name!r} is neither a folder nor a shipped checkpoint "
                      f"(shipped: {', '.join(names) or 'none'}); give the checkpoint folder "
                      "garmentfw train wrote (<run_dir>/checkpoints/final)")


def _trained_policy(folder: Path) -> dict[str, Any]:
    """``run.policy`` of the checkpoint's manifest (empty when it records none)."""
    manifest = folder / "checkpoint.json"
    try:
        data = json.loads(manifest.read_text())
    except (OSError, ValueError) as error:
        reason = "is missing" if isinstance(error, FileNotFoundError) else "cannot be read"
        raise ConfigError(f"policy.checkpoint = {str(folder)!r}: {manifest.name} {reason}; give a "
                          "folder garmentfw train wrote (<run_dir>/checkpoints/final)") from None
    config = data.get("config") if isinstance(data, dict) else None
    run = config.get("run") if isinstance(config, dict) else None
    policy = run.get("policy") if isinstance(run, dict) else None
    return dict(policy) if isinstance(policy, dict) else {}


def _config_class(name: str) -> type | None:
    from garmentfw import registry
    from garmentfw.errors import UnknownComponentError
    from garmentfw.registry import ComponentKind

    try:
        return registry.get(ComponentKind.POLICY, name).factory.config
    except UnknownComponentError:
        return None


def check_checkpoint(config: ValueMapConfig) -> Path:
    """The folder of ``config.checkpoint``, checked to exist, be readable and fit ``config``.

    Raises:
        ConfigError: In one line: missing, unreadable, or trained for another network.

    """
    assert config.checkpoint
    folder = checkpoint_path(config.checkpoint, type(config).SHIPPED)
    trained = _trained_policy(folder)
    if not trained:
        return folder  # written without its run's config: the weights are checked when loaded
    name = str(trained.get("name", ""))
    theirs = _config_class(name) if name else None
    if theirs is not None and not issubclass(type(config), theirs) and not issubclass(theirs, type(config)):
        raise ConfigError(f"policy.checkpoint = {str(folder)!r} holds a '{name}' network, which "
                          f"this policy ({type(config).__name__}) cannot load; give one of its own "
                          "checkpoints")
    for key in type(config).ARCHITECTURE:
        if key in trained and trained[key] != getattr(config, key):
            raise ConfigError(f"policy.checkpoint = {str(folder)!r} was trained with "
                              f"policy.{key}={trained[key]}, this run has policy.{key}="
                              f"{getattr(config, key)}; set policy.{key}={trained[key]} or give "
                              "another checkpoint")
    return folder
