"""The symmetric keypoint distance: a face-down garment is as flat as a face-up one."""

import math

import numpy as np
import pytest

from garmentfw.camera import top_down_camera
from garmentfw.garments import build_mesh, default_spec, target
from garmentfw.metrics import (
    keypoint_distance,
    keypoint_metrics,
    keypoint_symmetries,
    symmetric_keypoint_distance,
)
from garmentfw.rewards import CIKReward, CIKRewardConfig
from garmentfw.types import Observation, PrivilegedState

CAMERA = top_down_camera()


def _mirrored(category: str, axis: int = 0) -> tuple[Observation, Observation]:
    """(face-up flat, flat turned over about the body's long axis) observations of a garment."""
    mesh = build_mesh(default_spec(category))
    goal = target(mesh, CAMERA)
    flipped = mesh.rest_positions.copy()
    centre = np.mean(np.stack(list(goal.keypoints_world.values()))[:, axis])
    flipped[:, axis] = 2 * centre - flipped[:, axis]

    def observe(positions: np.ndarray) -> Observation:
        state = PrivilegedState(positions.astype(np.float32),
                                keypoints=mesh.keypoint_positions(positions))
        return Observation(rgb=np.zeros((128, 128, 3), np.uint8),
                           depth=np.full((128, 128), 2.0, np.float32), mask=goal.mask,
                           camera=CAMERA, state=state, target=goal)

    return observe(mesh.rest_positions), observe(flipped)


@pytest.mark.parametrize("category, count", [("long_sleeve", 2), ("tshirt", 2), ("pants", 2),
                                             ("skirt", 2), ("towel", 4)])
def test_each_template_has_its_own_symmetries(category, count):
    goal = target(build_mesh(default_spec(category)), CAMERA)
    found = keypoint_symmetries(goal.keypoints_world, goal.particle_positions)
    assert len(found) == count
    assert all(a == b for a, b in found[0].items())  # the identity first
    mirror = found[1]
    assert all(mirror[n] == n.replace("left", "right") if "left" in n
               else mirror[n] == n.replace("right", "left") for n in mirror)


def test_a_face_down_flat_shirt_scores_like_a_face_up_one():
    up, down = _mirrored("long_sleeve")
    named = keypoint_metrics(down)
    assert named["kd"] > 0.2  # by name, every left keypoint is where the right target is
    assert named["kd_sym"] == pytest.approx(0.0, abs=1e-6)
    assert keypoint_metrics(up)["kd_sym"] == pytest.approx(0.0, abs=1e-6)
    reward = CIKReward()
    assert reward.terms(None, down)["r_k"] == pytest.approx(0.0, abs=1e-6)
    assert reward.terms(None, down)["r_k_raw"] < -1.0  # the paper's term, by name
    by_name = CIKReward(CIKRewardConfig(keypoint_symmetry=False)).terms(None, down)["r_k"]
    length = math.sqrt(down.target.flat_area_m2)
    assert by_name == pytest.approx(-named["kd"] / length)


def test_a_towel_turned_over_either_way_is_flat():
    for axis in (0, 1):
        _, down = _mirrored("towel", axis)
        assert keypoint_metrics(down)["kd_sym"] == pytest.approx(0.0, abs=1e-6)
        assert keypoint_metrics(down)["kd"] > 0.1


def test_an_asymmetric_layout_or_outline_keeps_only_the_names():
    keypoints = {"a": np.array([0.0, 0.0]), "b": np.array([0.3, 0.0]), "c": np.array([0.0, 0.5])}
    assert len(keypoint_symmetries(keypoints)) == 1
    pair = {"left": np.array([-0.2, 0.0]), "right": np.array([0.2, 0.0])}
    assert len(keypoint_symmetries(pair)) == 2  # the x mirror (= the half turn) swaps them
    lopsided = np.array([[x, y] for x in np.arange(-0.2, 0.21, 0.02)
                         for y in np.arange(-0.1, 0.3 if x < 0 else 0.1, 0.02)])
    assert len(keypoint_symmetries(pair, lopsided)) == 1  # no reflection keeps the outline


def test_the_best_assignment_is_the_smallest_mean_distance():
    goal = {"left": np.array([-0.2, 0.0, 0.0]), "right": np.array([0.2, 0.0, 0.0])}
    now = {"left": np.array([0.25, 0.0, 0.0]), "right": np.array([-0.2, 0.1, 0.0])}
    found = keypoint_symmetries(goal)
    assert symmetric_keypoint_distance(now, goal, found) == pytest.approx((0.05 + 0.1) / 2)
    assert symmetric_keypoint_distance(now, goal, found[:1]) == pytest.approx(
        keypoint_distance(now, goal))
