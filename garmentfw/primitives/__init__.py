"""The built-in manipulation primitives: fling, pick-and-place and fold steps.

Written against :class:`garmentfw.core.Simulator` only, so they drive any simulator; optional
capabilities (:class:`ReachabilityAware`, :class:`TautnessSensor`, :class:`PrivilegedGrasp`)
are used when present. Unreachable and malformed actions raise
:class:`garmentfw.errors.UnreachableError` and :class:`garmentfw.errors.MalformedActionError`.
Importing this package imports only NumPy.
"""

from garmentfw.primitives.config import (
    CarryConfig,
    FlingConfig,
    FoldStepConfig,
    OnUnreachable,
    PickPlaceConfig,
)
from garmentfw.primitives.fling import Fling, fling_plan, fling_waypoints
from garmentfw.primitives.pick_place import FoldStep, PickPlace
from garmentfw.primitives.protocols import PrivilegedGrasp, ReachabilityAware, TautnessSensor

__all__ = [
    "CarryConfig",
    "Fling",
    "FlingConfig",
    "FoldStep",
    "FoldStepConfig",
    "OnUnreachable",
    "PickPlace",
    "PickPlaceConfig",
    "PrivilegedGrasp",
    "ReachabilityAware",
    "TautnessSensor",
    "fling_plan",
    "fling_waypoints",
]
