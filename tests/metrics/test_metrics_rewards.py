import math

import numpy as np
import pytest

from garmentfw import registry
from garmentfw.camera import top_down_camera
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind
from garmentfw.rewards import CIKReward, CIKRewardConfig, CoverageReward, keypoint_term
from garmentfw.types import GarmentTarget, Observation, PrivilegedState

CAMERA = top_down_camera()
PIXEL_M = 2.0 * 2.0 * math.tan(math.radians(39.6) / 2) / 128
TARGET_MASK = np.zeros((128, 128), bool)
TARGET_MASK[40:60, 30:70] = True  # 800 pixels
TARGET = GarmentTarget(
    mask=TARGET_MASK,
    particle_positions=np.zeros((4, 3), np.float32),
    keypoints_world={"left": np.array([-0.2, 0.0, 0.0]), "right": np.array([0.2, 0.0, 0.0])},
    keypoints_pixel={"left": np.zeros(2), "right": np.zeros(2)},
    flat_area_m2=800 * PIXEL_M**2,
)


def state(mask: np.ndarray, keypoint_error_m: float) -> Observation:
    keypoints = {n: p + [0.0, keypoint_error_m, 0.0] for n, p in TARGET.keypoints_world.items()}
    return Observation(
        rgb=np.zeros((128, 128, 3), np.uint8),
        depth=np.full((128, 128), 2.0, np.float32),
        mask=mask,
        camera=CAMERA,
        state=PrivilegedState(np.zeros((4, 3), np.float32), keypoints=keypoints),
        target=TARGET,
    )


def test_r_cik_on_hand_made_states():
    after_mask = np.roll(TARGET_MASK, 5, axis=1)  # coverage 1, IoU 35/45
    after, before = state(after_mask, 0.1), state(np.zeros((128, 128), bool), 0.6)
    reward = CIKReward(CIKRewardConfig(keypoint_length_m=0.5))
    value, terms = reward(None, before, after)
    assert terms["r_c"] == pytest.approx(1.0, abs=1e-9)
    assert terms["r_i"] == pytest.approx(35 / 45)
    assert terms["r_k"] == pytest.approx(-0.2)  # mean 0.1 m / 0.5 m
    assert terms["r_k_raw"] == pytest.approx(-0.2)  # sum of two 0.1 m errors
    assert terms["r_cik"] == pytest.approx(0.2 * 1.0 + 0.4 * 35 / 45 + 0.4 * -0.2)
    assert terms["r_c_before"] == 0.0 and terms["r_i_before"] == 0.0
    assert terms["r_k_before"] == pytest.approx(-1.2)  # 0.6 / 0.5, not clipped by default
    assert terms["r_cik_before"] == pytest.approx(-0.48)
    assert value == pytest.approx(terms["r_cik"] + 0.48) == terms["delta_r_cik"]
    _, clipped = CIKReward(CIKRewardConfig(keypoint_length_m=0.5, clip_keypoint_term=True))(
        None, before, after)
    assert clipped["r_k_before"] == -1.0 and clipped["r_cik_before"] == pytest.approx(-0.4)
    absolute, _ = CIKReward(CIKRewardConfig(keypoint_length_m=0.5, delta=False))(
        None, before, after
    )
    assert absolute == pytest.approx(terms["r_cik"])


def test_r_k_defaults_to_sqrt_flat_area_and_canonical_is_zero():
    r_k, raw = keypoint_term(state(TARGET_MASK, 0.1))
    assert r_k == pytest.approx(-0.1 / math.sqrt(TARGET.flat_area_m2))
    assert raw == pytest.approx(-0.2)
    value, terms = CIKReward()(None, state(TARGET_MASK, 0.1), state(TARGET_MASK, 0.0))
    assert terms["r_cik"] == pytest.approx(0.6)  # 0.2 * 1 + 0.4 * 1 + 0.4 * 0: the maximum
    assert value > 0


def test_weights_are_validated_and_keypoints_optional_without_weight():
    with pytest.raises(ConfigError, match="alpha"):
        CIKReward(CIKRewardConfig(alpha=0.7, beta=0.5))
    no_state = Observation(
        rgb=np.zeros((128, 128, 3), np.uint8),
        depth=np.full((128, 128), 2.0, np.float32),
        mask=TARGET_MASK,
        camera=CAMERA,
        target=TARGET,
    )
    value, terms = CIKReward(CIKRewardConfig(alpha=0.5, beta=0.5))(None, no_state, no_state)
    assert value == 0.0 and terms["r_cik"] == pytest.approx(1.0)


def test_coverage_reward_and_registry():
    value, terms = CoverageReward()(
        None, state(TARGET_MASK[:, ::-1] & False, 0), state(TARGET_MASK, 0)
    )
    assert value == pytest.approx(1.0) and terms["coverage_before"] == 0.0
    assert {"cik", "coverage", "funnels"} <= set(registry.components(ComponentKind.REWARD))
    built = registry.build(ComponentKind.REWARD, "cik")
    assert built.config.alpha == 0.2 and built.config.beta == 0.4
    metrics = set(registry.components(ComponentKind.METRIC))
    assert {"coverage", "iou", "keypoint_distance", "deformable_distance", "unfold"} <= metrics


def test_rewards_are_made_of_the_metric_components():
    from garmentfw.metrics.config import DeformableDistanceConfig, UnfoldMetricsConfig
    from garmentfw.metrics.observation import (
        CoverageMetric,
        DeformableDistanceMetric,
        ParticleCoverageMetric,
        UnfoldMetrics,
    )
    from garmentfw.rewards import FunnelsReward, FunnelsRewardConfig

    funnels = FunnelsReward(FunnelsRewardConfig(distance=DeformableDistanceConfig(inlier_fraction=0.2)))
    assert isinstance(funnels.metric, DeformableDistanceMetric)
    assert funnels.metric.config.inlier_fraction == 0.2
    assert isinstance(CoverageReward().metric, CoverageMetric)
    unfold = UnfoldMetrics(UnfoldMetricsConfig())
    particle = next(m for m in unfold.particles if isinstance(m, ParticleCoverageMetric))
    assert particle.config is unfold.config.particle_coverage
