"""The ``masks`` benchmark of the spatial action masks."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_benchmarks() -> dict[str, ComponentFactory]:
    """``garmentfw bench masks``."""
    return {
        "masks": ComponentFactory(
            target="garmentfw.bench.masks:main",
            summary="ms per observation of the 80-transform action masks, cached vs from scratch"),
    }
