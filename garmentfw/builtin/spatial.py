"""The decision-path benchmarks: ``masks``, ``policy`` and ``workers`` (rollout throughput)."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_benchmarks() -> dict[str, ComponentFactory]:
    """``garmentfw bench masks``, ``policy``, ``runtime`` and ``workers``."""
    return {
        "policy": ComponentFactory(
            target="garmentfw.bench.policy:main",
            summary="ms per decision and learner step of each value-map policy, vs a plain UNet"),
        "masks": ComponentFactory(
            target="garmentfw.bench.masks:main",
            summary="ms per observation of the 80-transform action masks, cached vs from scratch"),
        "runtime": ComponentFactory(
            target="garmentfw.bench.runtime:main",
            summary="ms per decision network of ONNX Runtime vs eager torch, same actions"),
        "workers": ComponentFactory(
            target="garmentfw.bench.workers:main",
            summary="env steps per hour of 1, 2, ... Ray rollout workers, vs one worker"),
    }
