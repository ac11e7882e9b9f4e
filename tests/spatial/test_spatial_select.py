import math

import numpy as np
import pytest

from garmentfw.spatial import (
    TransformSet,
    action_masks,
    observation_masks,
    optimize_fling_points,
    select_action,
    shoulder_keypoints,
    value_map_to_observation,
)
from garmentfw.spatial.demo import garment_observation
from garmentfw.spatial.select import NoValidActionError
from garmentfw.types import PrimitiveKind

F, P = PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE


def test_aom_straight_pairing_snaps_to_keypoints():
    points = np.array([[10.0, 10.0], [10.0, 30.0]])
    keys = np.array([[12.0, 11.0], [11.0, 28.0]])  # distances sqrt(5), sqrt(5)
    snapped, applied = optimize_fling_points(points, keys)
    assert applied
    np.testing.assert_array_equal(snapped, keys)


def test_aom_crossed_pairing_keeps_each_grasp_on_its_nearest_keypoint():
    points = np.array([[10.0, 30.0], [10.0, 10.0]])
    keys = np.array([[12.0, 11.0], [11.0, 28.0]])
    snapped, applied = optimize_fling_points(points, keys)
    assert applied
    np.testing.assert_array_equal(snapped, keys[[1, 0]])


def test_aom_keeps_points_when_one_distance_is_too_large():
    points = np.array([[10.0, 10.0], [10.0, 30.0]])
    snapped, applied = optimize_fling_points(points, np.array([[10.0, 16.0], [10.0, 31.0]]))
    assert not applied and (snapped == points).all()  # 6 px and 1 px
    _, at_delta = optimize_fling_points(points, np.array([[10.0, 15.0], [10.0, 30.0]]))
    assert not at_delta  # 5 px is not below delta = 5
    _, wider = optimize_fling_points(
        points, np.array([[10.0, 15.0], [10.0, 30.0]]), threshold_px=5.5
    )
    assert wider


def test_shoulder_keypoints_orders_left_first():
    keys = {
        "right_shoulder": np.array([1.0, 2.0]),
        "left_shoulder": np.array([3.0, 4.0]),
        "x": np.zeros(2),
    }
    np.testing.assert_array_equal(shoulder_keypoints(keys), [[3.0, 4.0], [1.0, 2.0]])
    assert shoulder_keypoints({"left_waist": np.zeros(2)}) is None


TS = TransformSet(rotations_rad=(0.0, math.pi), scales=(1.0,), fling_half_width_px=4.0)


def values(fling=None, pick=None):
    maps = {F: np.zeros((2, 128, 128), np.float32), P: np.zeros((2, 128, 128), np.float32)}
    for kind, entries in ((F, fling or []), (P, pick or [])):
        for (k, r, c), v in entries:
            maps[kind][k, r, c] = v
    return maps


def test_selection_masks_compares_primitives_and_decodes():
    obs = garment_observation()
    masks = observation_masks(TS, obs)
    on = np.argwhere(masks.fling[0])[0]
    off = np.argwhere(~masks.fling[0])[0]
    r, c = (int(i) for i in on)
    pr, pc = (int(i) for i in np.argwhere(masks.pick_place[1])[0])
    maps = values(fling=[((0, *off), 9.0), ((0, r, c), 0.5)], pick=[((1, pr, pc), 0.6)])
    chosen = select_action(TS, obs, maps, masks=masks)
    assert chosen.kind is P and chosen.choice.transform_index == 1  # the 9.0 fling is masked out
    assert chosen.choice.value == pytest.approx(0.6)
    assert chosen.info["transformed_pixel"] == [1, pr, pc]
    maps = values(fling=[((0, r, c), 0.7)], pick=[((1, pr, pc), 0.6)])
    fling = select_action(TS, obs, maps, masks=masks)
    assert fling.kind is F and fling.arms == ("left", "right")
    np.testing.assert_allclose(fling.picks_pixel, [[r, c - 4], [r, c + 4]])
    tie = select_action(
        TS, obs, values(fling=[((0, r, c), 0.6)], pick=[((1, pr, pc), 0.6)]), masks=masks
    )
    assert tie.kind is P  # fling only when strictly larger
    value_map = fling.choice.value_map
    assert value_map.shape == (128, 128) and value_map.dtype == np.float32
    assert value_map[r, c] == pytest.approx(0.7) == fling.choice.value
    assert np.nanmax(value_map) == fling.choice.value  # the map the argmax was taken from


def test_selection_without_masks_still_limits_fling_rotation_and_accepts_tensors():
    obs = garment_observation()
    torch = pytest.importorskip("torch")
    maps = values(fling=[((1, 60, 60), 5.0), ((0, 61, 61), 1.0)], pick=[((0, 10, 10), 2.0)])
    chosen = select_action(TS, obs, {k: torch.as_tensor(v) for k, v in maps.items()})
    assert chosen.kind is P  # the 5.0 fling sits in the 180 deg transform, not allowed


def test_no_valid_action_raises():
    obs = garment_observation()
    masks = action_masks(TS, np.zeros((128, 128), bool), obs.camera, arms=obs.arms)
    with pytest.raises(NoValidActionError, match="no valid action"):
        select_action(TS, obs, values(), masks=masks)


def test_aom_inside_selection_snaps_to_the_shoulders():
    obs = garment_observation()
    shoulders = np.array(
        [obs.target.keypoints_pixel["left_shoulder"], obs.target.keypoints_pixel["right_shoulder"]]
    )
    ts = TransformSet(
        rotations_rad=(0.0,),
        scales=(1.0,),
        fling_half_width_px=float(np.diff(shoulders[:, 1])[0] / 2),
    )
    centre = shoulders.mean(0) + [2.0, 1.0]  # 2 px off in row, 1 px in col
    r, c = (round(float(v)) for v in centre)
    maps = {F: np.zeros((1, 128, 128), np.float32)}
    maps[F][0, r, c] = 1.0
    chosen = select_action(ts, obs, maps, shoulders_px=shoulders)
    assert chosen.info["aom_applied"]
    np.testing.assert_allclose(chosen.picks_pixel, shoulders)
    far = select_action(ts, obs, maps, shoulders_px=shoulders + [0.0, 20.0])
    assert not far.info["aom_applied"]


def test_value_map_back_in_the_observation_frame():
    ts = TransformSet(rotations_rad=(math.pi / 2,), scales=(1.0,), image_size=(5, 5))
    grid = np.arange(25, dtype=np.float32).reshape(5, 5)
    back = value_map_to_observation(ts, 0, grid)
    # transformed = rot90(original, -1), so the original frame is rot90(transformed, +1)
    np.testing.assert_array_equal(back, np.rot90(grid, 1))
