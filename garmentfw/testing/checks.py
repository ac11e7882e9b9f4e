"""Conformance checks that every plugin's tests call.

Each ``check_<kind>`` runs small named checks (types and shapes, no NaN, seed determinism, ...)
and raises :class:`ConformanceError` listing every check that failed.
"""

from __future__ import annotations

import functools
import itertools
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from garmentfw.core import EpisodeSink, Policy, Primitive, Simulator
from garmentfw.types import (
    ArmBase,
    CameraModel,
    EpisodeMeta,
    Frame,
    Observation,
    PrimitiveAction,
    PrimitiveResult,
    StepRecord,
    TaskSpec,
)

__all__ = [
    "CheckFailure",
    "ConformanceError",
    "check_observation",
    "check_policy",
    "check_primitive",
    "check_simulator",
    "check_sink",
]


@dataclass(frozen=True)
class CheckFailure:
    """One failed named check."""

    check: str
    message: str


class ConformanceError(AssertionError):
    """A component failed one or more conformance checks."""

    def __init__(self, component: str, failures: Sequence[CheckFailure]) -> None:
        self.failures = tuple(failures)
        lines = "\n".join(f"  - {f.check}: {f.message}" for f in failures)
        super().__init__(f"{component} failed {len(failures)} conformance check(s):\n{lines}")


class _Checks:
    def __init__(self, component: str) -> None:
        self.component = component
        self.failures: list[CheckFailure] = []

    def run(self, name: str, check: Callable[[], None]) -> None:
        try:
            check()
        except Exception as error:  # a failing check, whatever raised it
            self.failures.append(CheckFailure(name, f"{type(error).__name__}: {error}"))

    def done(self) -> None:
        if self.failures:
            raise ConformanceError(self.component, self.failures)


def _expect(condition: bool, message: str) -> None:
    if not condition:
        raise AssertionError(message)


def check_observation(observation: Observation) -> None:
    """Types, shapes, units and finiteness of one observation."""
    _expect(isinstance(observation, Observation), f"not an Observation: {type(observation)}")
    rgb, depth, mask = observation.rgb, observation.depth, observation.mask
    _expect(rgb.dtype == np.uint8 and rgb.ndim == 3 and rgb.shape[2] == 3, f"rgb {rgb.dtype} {rgb.shape}")
    height, width = rgb.shape[:2]
    _expect(depth.dtype == np.float32 and depth.shape == (height, width), f"depth {depth.dtype} {depth.shape}")
    _expect(bool(np.isfinite(depth).all()), "depth has NaN or inf")
    _expect(float(depth.min()) >= 0.0, "depth is negative (it is a distance in metres)")
    _expect(mask.dtype == np.bool_ and mask.shape == (height, width), f"mask {mask.dtype} {mask.shape}")
    camera = observation.camera
    _expect(isinstance(camera, CameraModel), "camera is not a CameraModel")
    _expect((camera.height, camera.width) == (height, width), "camera size differs from the image")
    _expect(np.shape(camera.intrinsics) == (3, 3), "intrinsics must be 3x3")
    pose = np.asarray(camera.world_from_camera)
    _expect(pose.shape == (4, 4), "world_from_camera must be 4x4")
    _expect(bool(np.allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-5)), "pose rotation not orthonormal")
    if observation.state is not None:
        positions = observation.state.particle_positions
        _expect(positions.ndim == 2 and positions.shape[1] == 3, f"particles {positions.shape}")
        _expect(bool(np.isfinite(positions).all()), "particle positions have NaN or inf")
    if observation.target is not None:
        _expect(observation.target.mask.shape == (height, width), "target mask size differs")
        _expect(observation.target.flat_area_m2 > 0, "flat area must be positive")
    names = [arm.name for arm in observation.arms]
    _expect(all(isinstance(arm, ArmBase) for arm in observation.arms), "arms must be ArmBase records")
    _expect(len(set(names)) == len(names), f"arm names repeat: {names}")
    for arm, reach in observation.reach_maps.items():
        _expect(np.shape(reach) == (height, width), f"reach map of {arm!r} is {np.shape(reach)}")
        _expect(not names or arm in names, f"reach map of {arm!r}, an arm not in {names}")


def _check_arms(observation: Observation, arms: Sequence[str]) -> None:
    """The observation reports each of the simulator's arms (base pose and reach), in order."""
    names = tuple(arm.name for arm in observation.arms)
    _expect(names == tuple(arms), f"Observation.arms names {names}, the simulator has {tuple(arms)}: "
            "report every arm's base and reach (garmentfw.types.ArmBase)")
    _expect(all(arm.reach_m > 0 for arm in observation.arms), "an arm reaches nothing (reach_m = 0)")


def _same_observation(a: Observation, b: Observation) -> None:
    _expect(np.array_equal(a.rgb, b.rgb), "rgb differs")
    _expect(np.array_equal(a.depth, b.depth), "depth differs")
    _expect(np.array_equal(a.mask, b.mask), "mask differs")
    _expect(a.arms == b.arms, "arms differ")
    if a.state is not None and b.state is not None:
        _expect(
            np.array_equal(a.state.particle_positions, b.state.particle_positions), "particles differ"
        )


def check_simulator(make_sim: Callable[[], Simulator], task: TaskSpec) -> None:
    """Check a simulator: protocol, observation, its arms, determinism, grasp/move/release/settle.

    Args:
        make_sim: Creates a fresh simulator (called twice).
        task: A task to reset to.

    """
    checks = _Checks(f"simulator from {getattr(make_sim, '__name__', make_sim)!r}")
    sim = make_sim()
    other = make_sim()
    try:
        checks.run("protocol", lambda: _expect(isinstance(sim, Simulator), "missing Simulator methods"))
        first = sim.reset(task)
        checks.run("observation", lambda: check_observation(first))
        checks.run("privileged_state", lambda: _expect(first.state is not None, "no privileged state"))
        checks.run("arms", lambda: _check_arms(first, sim.arms))
        checks.run("arm_bases", lambda: _expect(tuple(sim.arm_bases()) == tuple(first.arms),
                                                "arm_bases() differs from the observation's arms"))
        checks.run("seed_determinism", lambda: _same_observation(first, other.reset(task)))
        checks.run("observe_is_stable", lambda: _same_observation(first, sim.observe()))
        checks.run("grasp_move_release", lambda: _exercise_grippers(sim))
    finally:
        sim.close()
        other.close()
    checks.done()


def _exercise_grippers(sim: Simulator) -> None:
    positions = sim.state().particle_positions
    arm = sim.arms[0]
    point = positions[int(np.argmin(np.linalg.norm(positions[:, :2], axis=1)))]  # both arms reach the centre
    counts = sim.grasp({arm: point})
    _expect(counts.get(arm, 0) > 0, f"grasping on a particle at {point} attached nothing")
    sim.move({arm: point + np.array([0.0, 0.0, 0.2])}, speed_m_s=0.5)
    lifted = sim.state().particle_positions
    _expect(float(lifted[:, 2].max()) > float(positions[:, 2].max()) + 0.1, "lifting did not raise the cloth")
    sim.release()
    sim.settle(max_time_s=3.0)
    after = sim.observe()
    check_observation(after)
    _expect(after.sim_time_s > 0.0, "sim time did not advance")


def check_primitive(primitive: Primitive, make_sim: Callable[[], Simulator], task: TaskSpec,
                    action: PrimitiveAction) -> None:
    """Check a primitive: it runs on a fresh simulator, reports frames and a valid observation."""
    checks = _Checks(f"primitive {type(primitive).__name__}")
    checks.run("protocol", lambda: _expect(isinstance(primitive, Primitive), "missing Primitive members"))
    sim = make_sim()
    frames: list[Frame] = []
    try:
        sim.reset(task)
        result = primitive.execute(sim, action, on_frame=frames.append)
        checks.run("result_type", lambda: _expect(isinstance(result, PrimitiveResult), f"{type(result)}"))
        checks.run("observation", lambda: check_observation(result.observation))
        checks.run("frames", lambda: _expect(len(frames) > 0, "no frames reported through on_frame"))
        checks.run("time_monotonic", lambda: _expect(
            all(a.sim_time_s <= b.sim_time_s for a, b in itertools.pairwise(frames)),
            "frame times go backwards"))
    finally:
        sim.close()
    checks.done()


def _check_action(action: PrimitiveAction, observation: Observation) -> None:
    _expect(isinstance(action, PrimitiveAction), f"not a PrimitiveAction: {type(action)}")
    _expect(bool(np.isfinite(action.picks_world).all()), "non-finite grasp points")
    if action.picks_pixel is not None:
        pixels = np.asarray(action.picks_pixel)
        h, w = observation.mask.shape
        inside = (pixels >= 0).all() and (pixels[:, 0] < h).all() and (pixels[:, 1] < w).all()
        _expect(bool(inside), f"grasp pixels {pixels.tolist()} outside the {h}x{w} image")
    choice = action.choice
    if choice is not None and choice.value_map is not None:  # recorded in the camera's frame
        _expect(choice.value_map.shape == observation.mask.shape,
                f"value map {choice.value_map.shape} is not in the {observation.mask.shape} "
                "observation frame")


def check_policy(make_policy: Callable[[], Policy], observation: Observation, *, seed: int = 0) -> None:
    """Check a policy: protocol, valid actions, same seed -> same actions."""
    checks = _Checks(f"policy from {getattr(make_policy, '__name__', make_policy)!r}")
    policy, twin = make_policy(), make_policy()
    checks.run("protocol", lambda: _expect(isinstance(policy, Policy), "missing Policy methods"))
    policy.reset(seed=seed)
    twin.reset(seed=seed)
    actions = [policy.act(observation) for _ in range(3)]
    for i, action in enumerate(actions):
        checks.run(f"action_{i}", functools.partial(_check_action, action, observation))

    def determinism() -> None:
        for a in actions:
            b = twin.act(observation)
            _expect(a.kind == b.kind and np.array_equal(a.picks_world, b.picks_world),
                    "same seed gave different actions")

    checks.run("seed_determinism", determinism)
    checks.done()


def check_sink(make_sink: Callable[[], EpisodeSink], meta: EpisodeMeta, steps: Sequence[StepRecord],
               *, frames: Sequence[Frame] = ()) -> None:
    """Check a sink: it accepts an episode and leaves a non-empty file when it says it wrote one."""
    checks = _Checks(f"sink from {getattr(make_sink, '__name__', make_sink)!r}")
    sink = make_sink()
    checks.run("protocol", lambda: _expect(isinstance(sink, EpisodeSink), "missing EpisodeSink methods"))
    with tempfile.TemporaryDirectory() as tmp:
        sink.open(meta, Path(tmp))
        for frame in frames:
            sink.frame(frame)
        for step in steps:
            sink.write(step)
        written = sink.close()
        if written is not None:
            path = Path(written)

            def file_written() -> None:
                _expect(path.is_file() and path.stat().st_size > 0, f"{path} missing or empty")

            checks.run("file_written", file_written)
    checks.done()
