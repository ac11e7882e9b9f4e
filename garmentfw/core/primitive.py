"""Primitive: a parameterised motion executed on a simulator."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

from garmentfw.core.simulator import FrameCallback, Simulator
from garmentfw.types import PrimitiveAction, PrimitiveKind, PrimitiveResult


@runtime_checkable
class Primitive(Protocol):
    """Turns a :class:`PrimitiveAction` into gripper motions on a simulator."""

    kind: PrimitiveKind
    """The kind of action this primitive executes."""

    def execute(
        self, sim: Simulator, action: PrimitiveAction, *, on_frame: FrameCallback | None = None
    ) -> PrimitiveResult:
        """Run the action to completion (including settling) and observe the result."""
        ...
