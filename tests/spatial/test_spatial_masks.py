import math

import numpy as np
import pytest

from garmentfw.camera import top_down_camera
from garmentfw.spatial import (
    TransformSet,
    action_masks,
    apply_mask,
    paper_reach_radius_px,
    reach_map,
    reach_maps_paper,
    transform_images,
)
from garmentfw.types import ArmBase, PrimitiveKind

SMALL_CAMERA = top_down_camera(width=7, height=5)
ARMS = ArmBase.facing_pair(0.765, reach_m=0.85)


def cols(*columns, row=2, shape=(5, 7)):
    mask = np.zeros(shape, bool)
    mask[row, list(columns)] = True
    return mask


def test_masks_equal_hand_computed_small_case():
    ts = TransformSet(
        rotations_rad=(0.0,),
        scales=(1.0,),
        image_size=(5, 7),
        fling_half_width_px=1.0,
        place_distance_px=2.0,
    )
    garment = cols(1, 2, 3, 4, 5)
    garment[1, 3] = True
    reach = {"left": np.zeros((5, 7), bool), "right": np.zeros((5, 7), bool)}
    reach["left"][:, :4] = True  # columns 0..3
    reach["right"][:, 3:] = True  # columns 3..6
    m = action_masks(ts, garment, SMALL_CAMERA, arms=ARMS, reach_maps=reach)
    np.testing.assert_array_equal(m.garment_pick_place[0], garment)
    np.testing.assert_array_equal(m.garment_fling[0], cols(2, 3, 4))  # centre and c -+ 1 on cloth
    # p&p: pick c and place c + 2 reached by one arm: left c <= 1, right 3 <= c <= 4
    np.testing.assert_array_equal(
        m.pick_place_arms["left"][0], np.isin(np.arange(7), [0, 1])[None].repeat(5, 0)
    )
    np.testing.assert_array_equal(
        m.workspace_pick_place[0], np.isin(np.arange(7), [0, 1, 3, 4])[None].repeat(5, 0)
    )
    # fling: left arm at c - 1 <= 3, right arm at c + 1 >= 3, both inside: 2 <= c <= 4
    np.testing.assert_array_equal(
        m.workspace_fling[0], np.isin(np.arange(7), [2, 3, 4])[None].repeat(5, 0)
    )
    assert not m.fling_swapped.any()
    np.testing.assert_array_equal(m.fling[0], cols(2, 3, 4))
    expected_pp = cols(1, 3, 4)
    expected_pp[1, 3] = True
    np.testing.assert_array_equal(m.pick_place[0], expected_pp)
    np.testing.assert_array_equal(m.for_kind(PrimitiveKind.FLING), m.fling)


def test_swapped_assignment_is_the_papers_union():
    ts = TransformSet(
        rotations_rad=(0.0,), scales=(1.0,), image_size=(5, 7), fling_half_width_px=1.0
    )
    garment = np.ones((5, 7), bool)
    reach = {"left": np.zeros((5, 7), bool), "right": np.zeros((5, 7), bool)}
    reach["left"][:, 4:] = True  # the arms reach only the far side (crossed)
    reach["right"][:, :3] = True
    both = action_masks(ts, garment, SMALL_CAMERA, arms=ARMS, reach_maps=reach)
    # right arm at c - 1 <= 2 and left arm at c + 1 >= 4: c == 3
    np.testing.assert_array_equal(
        both.fling_swapped[0], np.isin(np.arange(7), [3])[None].repeat(5, 0)
    )
    np.testing.assert_array_equal(both.fling, both.fling_swapped)
    ordered = action_masks(ts, garment, SMALL_CAMERA, arms=ARMS, reach_maps=reach,
                           fling_assignments="ordered")
    assert not ordered.fling.any()


def test_rotations_follow_the_hand_rule_and_limit_flings():
    ts = TransformSet(
        rotations_rad=(math.pi / 2, math.pi),
        scales=(1.0,),
        image_size=(5, 5),
        fling_half_width_px=1.0,
    )
    rng = np.random.default_rng(3)
    garment = rng.random((5, 5)) < 0.6
    camera = top_down_camera(width=5, height=5)
    m = action_masks(ts, garment, camera, arms=ArmBase.facing_pair(0.765, reach_m=10.0))
    # theta = 90 deg: transformed[r, c] = original[4 - c, r], i.e. the image turned clockwise
    np.testing.assert_array_equal(m.garment_pick_place[0], np.rot90(garment, -1))
    np.testing.assert_array_equal(m.garment_pick_place[1], np.rot90(garment, 2))
    np.testing.assert_array_equal(
        transform_images(ts, garment, interpolation="nearest")[0], np.rot90(garment, -1)
    )
    assert m.garment_fling[1].any() and not m.fling[1].any()  # 180 deg: no fling
    assert m.workspace_pick_place.all()


def test_reach_discs_in_world_and_paper_pixels():
    camera = top_down_camera()
    maps = reach_map(camera, ARMS)
    centre = (63, 63)
    assert maps["left"][centre] and maps["right"][centre]  # 0.765 m from both bases
    # a pixel about 0.5 m left of the centre: 0.27 m from the left base, 1.27 m from the right
    left_px = (63, 63 - round(0.5 / (4 * math.tan(math.radians(19.8)) / 128)))
    assert maps["left"][left_px] and not maps["right"][left_px]
    assert paper_reach_radius_px(128, 0.85, table_width_m=1.53) == 71  # floor(128 * 0.85 / 1.53)
    paper = reach_maps_paper((128, 128), 0.85, table_width_m=1.53)
    assert paper["left"][63, 0] and not paper["left"][63, 127] and paper["right"][63, 127]
    assert paper["left"][63, 70] and not paper["left"][63, 71]  # |70 + 0.5| <= 71 < 71.5


def test_apply_mask_numpy_and_torch():
    values = np.arange(6, dtype=np.float32).reshape(1, 2, 3)
    mask = values % 2 == 0
    out = apply_mask(values, mask)
    assert np.isneginf(out[~mask]).all() and (out[mask] == values[mask]).all()
    torch = pytest.importorskip("torch")
    out_t = apply_mask(torch.as_tensor(values), mask)
    np.testing.assert_array_equal(out_t.numpy(), out)
