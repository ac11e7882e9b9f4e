"""garmentfw: a dataset-and-plugin framework for robotic garment manipulation.

Importing this package is cheap: it pulls in neither torch nor sapien. Public names are loaded
on first access.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_EXPORTS = {
    "CameraModel": "garmentfw.types",
    "EpisodeMeta": "garmentfw.types",
    "Frame": "garmentfw.types",
    "GarmentCategory": "garmentfw.types",
    "GarmentSpec": "garmentfw.types",
    "GarmentTarget": "garmentfw.types",
    "Observation": "garmentfw.types",
    "PrimitiveAction": "garmentfw.types",
    "PrimitiveKind": "garmentfw.types",
    "PrimitiveResult": "garmentfw.types",
    "PrivilegedState": "garmentfw.types",
    "StepRecord": "garmentfw.types",
    "TaskSpec": "garmentfw.types",
    "ComponentFactory": "garmentfw.registry",
    "ComponentKind": "garmentfw.registry",
    "GarmentfwError": "garmentfw.errors",
    "hookimpl": "garmentfw.hooks",
    "run_episode": "garmentfw.rollout",
}

__all__ = [*sorted(_EXPORTS), "__version__"]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'garmentfw' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
