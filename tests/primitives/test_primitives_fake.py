"""The primitives are written against the Simulator protocol only: they drive the fake simulator.

(No SAPIEN here: fast unit tests of garmentfw.primitives.)
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from garmentfw.config import component_config
from garmentfw.errors import ConfigError, MalformedActionError, UnreachableError
from garmentfw.primitives import (
    CarryConfig,
    Fling,
    FlingConfig,
    FoldStep,
    FoldStepConfig,
    OnUnreachable,
    PickPlace,
    PickPlaceConfig,
    fling_waypoints,
)
from garmentfw.primitives._motion import privileged_sag_m
from garmentfw.registry import ComponentKind
from garmentfw.testing import FakeSimulator, check_primitive
from garmentfw.types import GarmentCategory, GarmentSpec, PrimitiveAction, PrimitiveKind, TaskSpec

TASK = TaskSpec(task_id="fake/0", seed=0,
                garment=GarmentSpec(category=GarmentCategory.TOWEL, shape_id="fake"))


def test_eq11_waypoints():
    config = FlingConfig(lift_height_m=0.7, place_height_m=0.06, centre_xy_m=(0.1, -0.1))
    path = fling_waypoints(config, 0.4, 0.3, 0.5)
    left = np.stack([p[0] for p in path])
    right = np.stack([p[1] for p in path])
    np.testing.assert_allclose(right[:, 0] - left[:, 0], 0.4)  # the width is kept
    np.testing.assert_allclose(left[:, 1] + 0.1, [0.0, 0.3, -0.2, 0.3])  # 0 -> f -> f-b -> f
    np.testing.assert_allclose(left[:, 2], [0.7, 0.7, 0.7, 0.06])  # h_l ... h_p


def test_privileged_sag():
    a, b = np.array([-0.2, 0.0, 0.7]), np.array([0.2, 0.0, 0.7])
    x = np.linspace(-0.2, 0.2, 41)
    straight = np.stack([x, np.zeros_like(x), np.full_like(x, 0.69)], 1)
    assert privileged_sag_m(straight, a, b) == pytest.approx(0.01)
    sagging = straight.copy()
    sagging[:, 2] = 0.7 - 0.1 * (1 - (x / 0.2) ** 2)
    assert privileged_sag_m(sagging, a, b) > 0.09
    assert privileged_sag_m(straight[:5], a, b) == float("inf")  # cloth does not span the gap


@pytest.mark.parametrize("primitive, action", [
    (Fling(), PrimitiveAction(kind=PrimitiveKind.FLING,
                              picks_world=np.array([[-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]]))),
    (PickPlace(), PrimitiveAction(kind=PrimitiveKind.PICK_PLACE,
                                  picks_world=np.array([[0.05, 0.05, 0.0]]),
                                  places_world=np.array([[0.2, 0.1, 0.0]]))),
    (FoldStep(), PrimitiveAction(kind=PrimitiveKind.FOLD_STEP,
                                 picks_world=np.array([[-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]]),
                                 places_world=np.array([[-0.05, 0.0, 0.0], [0.05, 0.0, 0.0]]))),
])
def test_primitives_drive_the_fake_simulator(primitive, action):
    check_primitive(primitive, FakeSimulator, TASK, action)


def test_fling_on_the_fake_lifts_to_h_l_and_lays_down():
    sim = FakeSimulator()
    sim.reset(TASK)
    frames = []
    action = PrimitiveAction(kind=PrimitiveKind.FLING,
                             picks_world=np.array([[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]]))
    result = Fling().execute(sim, action, on_frame=frames.append)
    heights = np.array([f.gripper_positions["left"][2] for f in frames if "left" in f.gripper_positions])
    assert heights.max() == pytest.approx(0.7, abs=0.02)
    assert result.info["grasped"]["left"] > 0 and result.info["grasped"]["right"] > 0
    assert float(result.observation.state.particle_positions[:, 2].max()) < 0.05


def test_bad_actions_say_what_is_wrong():
    sim = FakeSimulator()
    sim.reset(TASK)
    one = PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=np.zeros((1, 3)))
    with pytest.raises(MalformedActionError, match="2 grasp points"):
        Fling().execute(sim, one)
    no_place = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.zeros((1, 3)))
    with pytest.raises(MalformedActionError, match="places_world"):
        PickPlace().execute(sim, no_place)
    two = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.zeros((2, 3)),
                          places_world=np.zeros((2, 3)))
    with pytest.raises(MalformedActionError, match="1 to 1 grasps, got 2"):
        PickPlace().execute(sim, two)
    same_arm = PrimitiveAction(kind=PrimitiveKind.FOLD_STEP, picks_world=np.zeros((2, 3)),
                               places_world=np.zeros((2, 3)), arms=("left", "left"))
    with pytest.raises(MalformedActionError, match="one arm assigned to two grasps"):
        FoldStep().execute(sim, same_arm)
    third = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.zeros((1, 3)),
                            places_world=np.zeros((1, 3)), arms=("middle",))
    with pytest.raises(MalformedActionError, match="unknown arms"):
        PickPlace().execute(sim, third)


def test_fling_arms_from_the_action_are_respected():
    sim = FakeSimulator()
    sim.reset(TASK)
    frames = []
    action = PrimitiveAction(kind=PrimitiveKind.FLING, arms=("right", "left"),
                             picks_world=np.array([[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]]))
    Fling(FlingConfig(record_frames=True)).execute(sim, action, on_frame=frames.append)
    high = [f for f in frames if {"left", "right"} <= set(f.gripper_positions)
            and f.gripper_positions["left"][2] > 0.6]
    assert high and all(f.gripper_positions["left"][0] < f.gripper_positions["right"][0]
                        for f in high)


class _SensingFake(FakeSimulator):
    """The fake with wrist force sensors: 1 N load each; tension 50 N/m past 0.3 m apart."""

    def gripper_forces_n(self, arms):
        apart = abs(self._grippers["right"][0] - self._grippers["left"][0])
        tension = 50.0 * max(0.0, apart - 0.3)
        return {"left": np.array([tension, 0.0, -1.0]), "right": np.array([-tension, 0.0, -1.0])}


def test_fling_stretches_until_the_force_sensors_read_taut():
    from garmentfw.primitives import TautnessSensor

    sim = _SensingFake()
    assert isinstance(sim, TautnessSensor)
    sim.reset(TASK)
    action = PrimitiveAction(kind=PrimitiveKind.FLING,
                             picks_world=np.array([[-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]]))
    result = Fling(FlingConfig(taut_tension_ratio=1.5)).execute(sim, action)
    # 0.20 m apart, then 2 cm steps: 50 (w - 0.3) >= 1.5 x 1 N first at w = 0.34 m
    assert result.info["width_m"] == pytest.approx(0.34)
    assert result.info["tension_n"] == pytest.approx(2.0)
    assert result.info["load_n"] == pytest.approx(1.0)
    plain = FakeSimulator()
    plain.reset(TASK)
    assert "sag_m" in Fling().execute(plain, action).info  # no sensors: the privileged sag


class _ReachingFake(FakeSimulator):
    """The fake whose arms report what their reach discs (Observation.arms) cover."""

    def reachable(self, paths):
        bases = {arm.name: arm for arm in self.arm_bases()}
        return {arm: all(bases[arm].distance_xy_m(p) <= bases[arm].reach_m for p in points)
                for arm, points in paths.items()}


def test_unreachable_actions_raise_or_are_flagged_by_one_enum():
    sim = _ReachingFake()
    before = sim.reset(TASK)
    # the left base is at x = -0.765 m with 0.85 m reach: a place at x = +0.3 m is 1.065 m away
    far = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.array([[-0.1, 0.0, 0.0]]),
                          places_world=np.array([[0.3, 0.0, 0.0]]), arms=("left",))
    with pytest.raises(UnreachableError, match="left arm"):
        PickPlace(PickPlaceConfig(on_unreachable=OnUnreachable.ERROR)).execute(sim, far)
    flagged = PickPlace().execute(sim, far)  # flag is the default: nothing moves
    assert not flagged.reachable and flagged.info["unreachable"] == "pick_place path"
    np.testing.assert_array_equal(flagged.observation.state.particle_positions,
                                  before.state.particle_positions)
    near = dataclasses.replace(far, arms=("right",))  # 0.865 and 0.465 m from the right base
    assert not PickPlace().execute(sim, near).reachable
    closer = dataclasses.replace(far, places_world=np.array([[0.05, 0.0, 0.0]]))  # 0.815 m
    assert PickPlace().execute(sim, closer).reachable


def test_carry_configs_share_their_fields_and_keep_their_defaults_and_keys():
    shared = [f.name for f in dataclasses.fields(CarryConfig)]
    assert [f.name for f in dataclasses.fields(PickPlaceConfig)] == shared
    assert [f.name for f in dataclasses.fields(FoldStepConfig)] == shared
    pick, fold = PickPlaceConfig(), FoldStepConfig()
    assert (pick.lift_height_m, pick.place_offset_m, pick.approach_m) == (0.25, 0.005, 0.005)
    assert (fold.lift_height_m, fold.place_offset_m, fold.approach_m) == (0.08, 0.02, 0.0)
    assert (fold.lift_speed_m_s, fold.move_speed_m_s, fold.settle_time_s) == (0.5, 0.5, 1.0)
    # the recipe keys stay primitives.<name>.<field>, with the ranges declared once
    _, config = component_config(ComponentKind.PRIMITIVE, {"name": "fold_step", "approach_m": 0.01},
                                 path="primitives.fold_step")
    assert isinstance(config, FoldStepConfig) and config.approach_m == 0.01
    assert config.lift_height_m == 0.08
    with pytest.raises(ConfigError, match=r"primitives.fold_step.lift_height_m = 0.0 is out of range: "
                                          r"must be > 0 m"):
        component_config(ComponentKind.PRIMITIVE, {"name": "fold_step", "lift_height_m": 0},
                         path="primitives.fold_step")
    with pytest.raises(ConfigError, match=r"FoldStepConfig.move_speed_m_s = -1"):
        FoldStepConfig(move_speed_m_s=-1)


class _RefusingFake(FakeSimulator):
    """The fake whose second move is refused half-way (a path its reach check let through)."""

    moves = 0

    def move(self, targets, **kwargs):
        self.moves += 1
        if self.moves == 2:
            raise UnreachableError("the left arm cannot follow the path within its joint limits")
        return super().move(targets, **kwargs)


def test_a_move_refused_half_way_lets_go_and_is_flagged():
    for primitive, action in (
        (Fling(), PrimitiveAction(kind=PrimitiveKind.FLING,
                                  picks_world=np.array([[-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]]))),
        (PickPlace(), PrimitiveAction(kind=PrimitiveKind.PICK_PLACE,
                                      picks_world=np.array([[-0.1, 0.0, 0.0]]),
                                      places_world=np.array([[0.0, 0.1, 0.0]]))),
    ):
        sim = _RefusingFake()
        sim.reset(TASK)
        result = primitive.execute(sim, action)
        assert not result.reachable and "joint limits" in result.info["unreachable"]
        assert not sim._grasps  # let go
        strict = type(primitive)(type(primitive.config)(on_unreachable=OnUnreachable.ERROR))
        sim = _RefusingFake()
        sim.reset(TASK)
        with pytest.raises(UnreachableError, match="joint limits"):
            strict.execute(sim, action)
