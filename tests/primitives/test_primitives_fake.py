"""The primitives are written against the Simulator protocol only: they drive the fake simulator.

(No SAPIEN here: fast unit tests of garmentfw.primitives.)
"""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.primitives import (
    Fling,
    FlingConfig,
    FoldStep,
    PickPlace,
    UnreachableActionError,
    fling_waypoints,
)
from garmentfw.primitives._motion import privileged_sag_m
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
    with pytest.raises(UnreachableActionError, match="2 grasp points"):
        Fling().execute(sim, one)
    no_place = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.zeros((1, 3)))
    with pytest.raises(UnreachableActionError, match="places_world"):
        PickPlace().execute(sim, no_place)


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
