"""Optional simulator capabilities that primitives use when a simulator has them."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

import numpy as np

from garmentfw.errors import GarmentfwError

__all__ = ["ReachabilityAware", "TautnessSensor", "UnreachableActionError"]


class UnreachableActionError(GarmentfwError):
    """An action whose gripper paths the assigned arms cannot follow."""


@runtime_checkable
class ReachabilityAware(Protocol):
    """A simulator that can tell whether its arms can follow gripper paths."""

    def reachable(self, paths: Mapping[str, np.ndarray]) -> Mapping[str, bool]:
        """Arm name -> whether it can follow its (K, 3) polyline path (metres) from where it is."""
        ...


@runtime_checkable
class TautnessSensor(Protocol):
    """A simulator that measures how taut the cloth is between two grippers."""

    def cloth_sag_m(self, arms: tuple[str, str]) -> float:
        """Vertical sag of the cloth's top edge between two grippers, metres (inf: no cloth)."""
        ...
