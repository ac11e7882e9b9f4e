"""The fake simulator and its task sampler (core unit tests and the first demo)."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory
from garmentfw.testing.fake_sim import FakeSimulatorConfig, FakeTaskSamplerConfig


@hookimpl
def garmentfw_register_simulators() -> dict[str, ComponentFactory]:
    """The fake particle-grid simulator."""
    return {
        "fake": ComponentFactory(
            target="garmentfw.testing.fake_sim:FakeSimulator",
            config=FakeSimulatorConfig,
            summary="particle-grid stand-in for unit tests of the core (not physics)",
        )
    }


@hookimpl
def garmentfw_register_task_samplers() -> dict[str, ComponentFactory]:
    """Fake towel tasks."""
    return {
        "fake": ComponentFactory(
            target="garmentfw.testing.fake_sim:FakeTaskSampler",
            config=FakeTaskSamplerConfig,
            summary="crumpled fake towels for the fake simulator",
        )
    }
