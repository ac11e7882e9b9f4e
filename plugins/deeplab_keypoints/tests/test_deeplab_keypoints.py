"""DeepLabv3 keypoints: heatmap round trip, labels that move with the image, sides, training steps."""

from __future__ import annotations

import numpy as np
import pytest
from garmentfw_deeplab_keypoints import (
    DeepLabKeypointDetector,
    DeepLabKeypointsConfig,
    KeypointTrainer,
    augment,
    gaussian_heatmaps,
    heatmap_peaks,
)

from garmentfw import registry
from garmentfw.errors import ConfigError
from garmentfw.keypoints import name_by_side
from garmentfw.registry import ComponentKind
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import GarmentCategory


def test_a_heatmap_peak_is_found_to_a_tenth_of_a_pixel():
    truth = np.array([[20.3, 40.7], [100.0, 5.25], [np.nan, np.nan], [64.5, 300.0]])
    maps = gaussian_heatmaps(truth, (128, 128), sigma_px=2.0)
    assert maps.shape == (4, 128, 128) and maps[0].max() > 0.9
    assert not maps[2].any() and not maps[3].any()  # unlabelled or outside: empty
    peaks, confidence = heatmap_peaks(maps[:2])
    assert np.abs(peaks - truth[:2]).max() < 0.1
    assert np.all(confidence > 0.9)


def test_augmentation_moves_each_label_with_its_image_point():
    rng = np.random.default_rng(0)
    labels = np.array([[30.0, 40.0], [90.0, 70.0], [64.0, 20.0]])
    image = np.zeros((128, 128, 3), np.uint8)
    for channel, (row, col) in enumerate(labels):  # one small blob per label, one channel each
        rr, cc = np.mgrid[:128, :128]
        image[..., channel] = np.clip(255 * np.exp(-((rr - row) ** 2 + (cc - col) ** 2) / 8.0), 0, 255)
    for _ in range(4):
        angle, scale = float(rng.uniform(-np.pi, np.pi)), float(rng.uniform(0.8, 1.2))
        warped, moved = augment(image, labels, angle, scale)
        for channel in range(3):
            weights = warped[..., channel].astype(np.float64)
            rr, cc = np.mgrid[:128, :128]
            centroid = np.array([(rr * weights).sum(), (cc * weights).sum()]) / weights.sum()
            assert np.linalg.norm(centroid - moved[channel]) < 0.5, (angle, scale, channel)


def test_left_and_right_are_named_by_the_side_they_lie_on():
    upright = {"left_shoulder": (-0.2, 0.3), "right_shoulder": (0.2, 0.3),
               "left_bottom": (-0.2, -0.3), "right_bottom": (0.2, -0.3),
               "left_sleeve": (-0.5, 0.1), "right_sleeve": (0.5, 0.1)}
    kept = name_by_side({k: np.array(v) for k, v in upright.items()})
    assert all(np.allclose(kept[k], v) for k, v in upright.items())
    mirrored = {k: np.array([-x, y]) for k, (x, y) in upright.items()}  # face down: sides swap
    named = name_by_side(mirrored)
    assert np.allclose(named["left_sleeve"], (-0.5, 0.1)) and np.allclose(named["right_shoulder"], (0.2, 0.3))
    turned = name_by_side({k: np.array([-y, x]) for k, (x, y) in upright.items()})  # 90 deg: no swap
    assert np.allclose(turned["left_sleeve"], (-0.1, -0.5))


def test_a_few_training_steps_fit_one_batch_and_the_detector_reads_the_peaks():
    obs = garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))
    config = DeepLabKeypointsConfig(learning_rate=1e-3, batch_size=2)
    trainer = KeypointTrainer(config, GarmentCategory.LONG_SLEEVE)
    labels = np.array([[40.0, 20.0], [40.0, 100.0], [30.0, 50.0], [30.0, 75.0], [90.0, 50.0],
                       [90.0, 75.0]])
    images = np.repeat(np.asarray(obs.rgb, np.uint8)[None], 2, 0)
    keypoints = np.repeat(labels[None], 2, 0)
    rng = np.random.default_rng(0)
    first = trainer.update(images, keypoints, rng)["loss"]
    for _ in range(5):
        last = trainer.update(images, keypoints, None)["loss"]
    assert 0.0 < last < first
    detector = registry.build(ComponentKind.KEYPOINT_DETECTOR, "deeplab", config)
    assert isinstance(detector, DeepLabKeypointDetector)
    detector._trainers[GarmentCategory.LONG_SLEEVE] = trainer
    found = detector.detect(obs, GarmentCategory.LONG_SLEEVE)
    assert set(found) <= set(KeypointTrainer(config, GarmentCategory.LONG_SLEEVE).names)
    with pytest.raises(ConfigError, match="no keypoint detector for towel"):
        detector.detect(obs, GarmentCategory.TOWEL)
