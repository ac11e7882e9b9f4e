"""garmentfw: a dataset-and-plugin framework for robotic garment manipulation.

Importing this package is cheap: it pulls in neither torch nor sapien. Public names are loaded
on first access.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.errors import GarmentfwError as GarmentfwError
    from garmentfw.hooks import hookimpl as hookimpl
    from garmentfw.registry import ComponentFactory as ComponentFactory
    from garmentfw.registry import ComponentKind as ComponentKind
    from garmentfw.rollout import run_episode as run_episode
    from garmentfw.types import CameraModel as CameraModel
    from garmentfw.types import EpisodeMeta as EpisodeMeta
    from garmentfw.types import Frame as Frame
    from garmentfw.types import GarmentCategory as GarmentCategory
    from garmentfw.types import GarmentSpec as GarmentSpec
    from garmentfw.types import GarmentTarget as GarmentTarget
    from garmentfw.types import Observation as Observation
    from garmentfw.types import PrimitiveAction as PrimitiveAction
    from garmentfw.types import PrimitiveKind as PrimitiveKind
    from garmentfw.types import PrimitiveResult as PrimitiveResult
    from garmentfw.types import PrivilegedState as PrivilegedState
    from garmentfw.types import StepRecord as StepRecord
    from garmentfw.types import TaskSpec as TaskSpec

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
