"""garmentfw: a dataset-and-plugin framework for robotic garment manipulation.

Importing this package is cheap: it pulls in neither torch nor sapien. Public names are loaded
on first access.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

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

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = [*__all__, "__version__"]
