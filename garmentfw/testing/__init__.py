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
from garmentfw.testing.training import FAKE_TRAINING, check_training, fake_transitions

__all__ = [
    "FAKE_TRAINING",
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
    "check_training",
    "fake_transitions",
]
