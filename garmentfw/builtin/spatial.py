"""The ``masks`` benchmark of the spatial action masks and the ``policy`` one of value-map policies."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_benchmarks() -> dict[str, ComponentFactory]:
    """``garmentfw bench masks`` and ``garmentfw bench policy``."""
    return {
        "policy": ComponentFactory(
            target="garmentfw.bench.policy:main",
            summary="ms per decision and learner step of each value-map policy, vs a plain UNet"),
        "masks": ComponentFactory(
            target="garmentfw.bench.masks:main",
            summary="ms per observation of the 80-transform action masks, cached vs from scratch"),
    }
