"""Testing helpers: conformance checks for plugins and a fake simulator for core unit tests."""

from garmentfw.testing.checks import (
    CheckFailure,
    ConformanceError,
    check_observation,
    check_policy,
    check_primitive,
    check_simulator,
    check_sink,
)
from garmentfw.testing.fake_sim import (
    FakeSimulator,
    FakeSimulatorConfig,
    FakeTaskSampler,
    FakeTaskSamplerConfig,
)

__all__ = [
    "CheckFailure",
    "ConformanceError",
    "FakeSimulator",
    "FakeSimulatorConfig",
    "FakeTaskSampler",
    "FakeTaskSamplerConfig",
    "check_observation",
    "check_policy",
    "check_primitive",
    "check_simulator",
    "check_sink",
]
