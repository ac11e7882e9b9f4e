import math

import numpy as np
import pytest

from garmentfw.metrics import (
    deformable_distance,
    keypoint_distance,
    keypoint_distance_sum,
    particle_coverage,
    particle_distance,
    particle_grid_area_m2,
    rigid_align_2d,
)


def grid(nx=26, ny=21, d=0.02) -> np.ndarray:
    xs, ys = np.arange(nx) * d - (nx - 1) * d / 2, np.arange(ny) * d - (ny - 1) * d / 2
    xy = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    return np.c_[xy, np.zeros(len(xy))]


def test_particle_grid_area_of_a_flat_grid_is_its_extent():
    flat = grid()
    assert particle_grid_area_m2(flat, particle_radius_m=0.01) == pytest.approx(
        0.52 * 0.42, rel=1e-9
    )
    assert particle_grid_area_m2(flat[:1], particle_radius_m=0.01) == pytest.approx(
        0.02**2, rel=1e-9
    )
    assert particle_grid_area_m2(np.zeros((0, 3))) == 0.0


def test_particle_coverage_flat_folded_and_lifted():
    flat = grid()
    assert particle_coverage(flat, flat) == 1.0
    folded = flat.copy()
    top = folded[:, 0] > 0.0
    folded[top, 0] = -folded[top, 0]  # fold the right half onto the left half
    # 13 of 26 columns remain: half the extent
    assert particle_coverage(folded, flat) == pytest.approx(0.5, abs=0.01)
    lifted = flat + [0.0, 0.0, 0.3]  # height does not change the top-down area
    assert particle_coverage(lifted, flat) == 1.0


def test_particle_distance_hand_values():
    flat = grid()
    moved = flat + [0.03, 0.04, 0.0]
    assert particle_distance(moved, flat) == pytest.approx(0.05, abs=1e-12)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        particle_distance(flat[:-1], flat)


def test_rigid_align_recovers_rotation_and_translation():
    rng = np.random.default_rng(0)
    src = rng.normal(size=(50, 2))
    angle = 0.7
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    dst = src @ rot.T + [0.3, -0.1]
    r, t = rigid_align_2d(src, dst)
    np.testing.assert_allclose(r, rot, atol=1e-12)
    np.testing.assert_allclose(t, [0.3, -0.1], atol=1e-12)


def test_deformable_distance_separates_rigid_and_deformable_parts():
    goal = grid()
    area = 0.52 * 0.42
    shift = np.array([0.06, 0.08, 0.0])
    moved = deformable_distance(goal + shift, goal, area)
    assert moved.deformable == pytest.approx(0.0, abs=1e-9)
    assert moved.rigid == pytest.approx(0.1 / math.sqrt(area), rel=1e-9)
    assert not moved.flipped
    mirrored = goal.copy()
    mirrored[:, 0] = -mirrored[:, 0]  # the garment turned over
    flipped = deformable_distance(mirrored, goal, area)
    assert flipped.flipped and flipped.deformable == pytest.approx(0.0, abs=1e-9)
    squashed = goal * [0.5, 1.0, 1.0]
    assert deformable_distance(squashed, goal, area).deformable > 0.05
    assert deformable_distance(goal, goal, area).rigid == pytest.approx(0.0, abs=1e-12)


def test_keypoint_distance_hand_values():
    current = {
        "a": np.array([0.03, 0.0, 0.0]),
        "b": np.array([0.0, 0.05, 0.0]),
        "extra": np.ones(3),
    }
    target = {"a": np.zeros(3), "b": np.zeros(3), "other": np.zeros(3)}
    assert keypoint_distance(current, target) == pytest.approx(0.04)
    assert keypoint_distance_sum(current, target) == pytest.approx(0.08)
    with pytest.raises(ValueError, match="no keypoint"):
        keypoint_distance({"x": np.zeros(3)}, target)


def test_aligned_particle_distance_ignores_where_the_garment_lies_on_the_table():
    from garmentfw.metrics import aligned_particle_distance, particle_distance

    rng = np.random.default_rng(3)
    target = np.column_stack([rng.uniform(-0.3, 0.3, (200, 2)), rng.uniform(0.0, 0.05, 200)])
    angle = 0.7
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    moved = np.column_stack([target[:, :2] @ turn.T + [0.2, -0.1], target[:, 2]])
    assert particle_distance(moved, target) > 0.1
    assert aligned_particle_distance(moved, target) < 1e-9
    lifted = moved + [0.0, 0.0, 0.02]  # heights are kept: a lift still counts
    assert aligned_particle_distance(lifted, target) == pytest.approx(0.02)
    noisy = target + rng.normal(0.0, 0.01, target.shape)
    assert aligned_particle_distance(noisy, target) <= particle_distance(noisy, target)
