import math

import numpy as np
import pytest

from garmentfw.camera import top_down_camera
from garmentfw.metrics import (
    CoverageMetric,
    IoUMetric,
    MetricInputError,
    UnfoldMetrics,
    coverage,
    iou,
    mask_area_m2,
    observation_coverage,
    pixel_area_map_m2,
)
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import Observation

CAMERA = top_down_camera()
PIXEL_M = 2.0 * 2.0 * math.tan(math.radians(39.6) / 2) / 128  # footprint side of one pixel


def rect(rows: slice, cols: slice, shape=(128, 128)) -> np.ndarray:
    mask = np.zeros(shape, bool)
    mask[rows, cols] = True
    return mask


def test_pixel_area_is_the_top_down_footprint():
    areas = pixel_area_map_m2(CAMERA)
    assert areas.shape == (128, 128)
    np.testing.assert_allclose(areas, PIXEL_M**2, rtol=1e-9)
    assert areas.sum() == pytest.approx((128 * PIXEL_M) ** 2, rel=1e-9)


def test_coverage_of_exact_rectangle_and_empty_mask():
    mask = rect(slice(40, 60), slice(30, 70))  # 20 x 40 = 800 pixels
    assert mask_area_m2(mask, CAMERA) == pytest.approx(800 * PIXEL_M**2, rel=1e-9)
    assert coverage(mask, CAMERA, 800 * PIXEL_M**2) == pytest.approx(1.0, abs=1e-9)
    assert coverage(mask, CAMERA, 1600 * PIXEL_M**2) == pytest.approx(0.5, abs=1e-9)
    assert coverage(np.zeros((128, 128), bool), CAMERA, 0.3) == 0.0
    with pytest.raises(ValueError, match="positive"):
        coverage(mask, CAMERA, 0.0)


def test_iou_of_rectangle_shifted_by_k_pixels():
    a = rect(slice(40, 60), slice(30, 70))
    for k in (1, 5, 13):
        b = rect(slice(40, 60), slice(30 + k, 70 + k))
        # intersection 20 * (40 - k), union 20 * (40 + k)
        assert iou(a, b) == pytest.approx((40 - k) / (40 + k), abs=1e-12)
    assert iou(a, rect(slice(40, 60), slice(80, 90))) == 0.0
    empty = np.zeros((128, 128), bool)
    assert iou(empty, empty) == 0.0
    assert iou(a, a) == 1.0


def test_canonical_flat_garment_scores_perfectly():
    obs = garment_observation("long_sleeve")
    values = UnfoldMetrics()(None, obs)
    assert values["coverage"] == pytest.approx(1.0, abs=0.03)  # rasterisation of the outline
    assert values["iou"] == 1.0
    assert values["kd"] == 0.0
    assert values["kd_px"] == pytest.approx(0.0, abs=1e-9)
    assert values["kd_norm"] == 0.0
    assert values["particle_distance"] == 0.0
    assert values["coverage_particles"] == 1.0


def test_garment_shifted_by_k_pixels_matches_hand_iou_and_kd():
    base = garment_observation("pants")
    a = base.target.mask
    for k in (2, 6):
        shifted = garment_observation("pants", shift_m=(k * PIXEL_M, 0.0))
        rolled = np.roll(a, k, axis=1)  # the target moved by exactly k columns
        # the rendered mask is that roll up to a few edge pixels (the garment's two layers sit
        # up to 2 cm above the table, where a pixel spans slightly less)
        assert (shifted.mask ^ rolled).sum() <= 0.002 * a.size
        hand = (a & rolled).sum() / (a | rolled).sum()
        assert IoUMetric()(None, shifted)["iou"] == pytest.approx(hand, abs=0.01)
        assert hand < 1.0
        values = UnfoldMetrics()(None, shifted)
        assert values["kd"] == pytest.approx(k * PIXEL_M, rel=1e-6)
        assert values["kd_px"] == pytest.approx(k, rel=0.01)
        assert values["coverage"] == pytest.approx(
            UnfoldMetrics()(None, base)["coverage"], abs=0.01
        )


def test_metrics_without_target_say_what_is_missing():
    obs = garment_observation()
    bare = Observation(rgb=obs.rgb, depth=obs.depth, mask=obs.mask, camera=obs.camera)
    with pytest.raises(MetricInputError, match=r"observation\.target"):
        CoverageMetric()(None, bare)
    assert observation_coverage(bare) is None
    assert observation_coverage(obs) == pytest.approx(CoverageMetric()(None, obs)["coverage"])
    no_state = Observation(
        rgb=obs.rgb, depth=obs.depth, mask=obs.mask, camera=obs.camera, target=obs.target
    )
    assert set(UnfoldMetrics()(None, no_state)) == {"coverage", "iou"}
