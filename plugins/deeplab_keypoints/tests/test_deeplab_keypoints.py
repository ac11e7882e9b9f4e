"""DeepLabv3 keypoints: heatmap round trip, labels that move with the image, sides, training steps."""

from __future__ import annotations

import json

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


def test_a_peak_between_two_grid_nodes_is_found_between_them_not_on_one():
    import torch
    import torch.nn.functional as F

    coarse = torch.zeros(1, 1, 8, 8, dtype=torch.float64)  # the grid of a stride-16 head
    coarse[0, 0, 1, 2] = coarse[0, 0, 1, 3] = 0.8  # nodes at image pixels (23.5, 39.5), (23.5, 55.5)
    heat = F.interpolate(coarse, size=(128, 128), mode="bilinear", align_corners=False)[0].numpy()
    argmax = np.array(np.unravel_index(np.argmax(heat[0]), heat[0].shape), float)
    (peak,), (confidence,) = heatmap_peaks(heat)
    midway = np.array([23.5, 47.5])
    assert np.linalg.norm(argmax - midway) > 6.0  # the maximum sits on one node's end
    assert np.linalg.norm(peak - midway) < 1.0 and 0.7 < confidence <= 0.8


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


def test_a_fresh_network_starts_at_the_heatmap_prior():
    from garmentfw_deeplab_keypoints.modeling import HEATMAP_PRIOR

    obs = garment_observation("long_sleeve")
    trainer = KeypointTrainer(DeepLabKeypointsConfig(), GarmentCategory.LONG_SLEEVE)
    maps = trainer.heatmaps(np.asarray(obs.rgb, np.uint8)[None])
    assert maps.shape == (1, 6, 128, 128)
    assert abs(float(np.median(maps)) - HEATMAP_PRIOR) < 0.5 * HEATMAP_PRIOR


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


def test_calibrated_eval_maps_come_close_to_the_train_mode_maps_of_the_same_batch():
    import torch

    torch.manual_seed(0)  # dropout
    images = np.stack([np.asarray(garment_observation("long_sleeve", rotation_rad=a).rgb, np.uint8)
                       for a in (0.0, 0.5, -0.5, 1.0)])
    trainer = KeypointTrainer(DeepLabKeypointsConfig(learning_rate=1e-3, batch_size=4),
                              GarmentCategory.LONG_SLEEVE)
    labels = np.repeat(np.array([[40.0, 20.0], [40.0, 100.0], [30.0, 50.0], [30.0, 75.0],
                                 [90.0, 50.0], [90.0, 75.0]])[None], 4, 0)
    for _ in range(3):
        trainer.update(images, labels, None)
    trainer.network.train()
    for module in trainer.network.modules():
        if isinstance(module, torch.nn.Dropout):
            module.eval()
    with torch.no_grad():
        batch_maps = torch.sigmoid(trainer.network(trainer.batch(images, labels, None)[0])).numpy()

    before = np.abs(trainer.heatmaps(images) - batch_maps).max()
    trainer.calibrate(images, batch=4)
    after = np.abs(trainer.heatmaps(images) - batch_maps).max()
    assert before > 0.5  # the running statistics lag: the eval maps are other maps
    # a 4-image batch's unbiased variance is 4/3 of its own at the pooled ASPP branch: close, not equal
    assert after < 0.25 * before
    assert not trainer.network.training


def test_the_learning_rate_drops_tenfold_at_each_given_epoch():
    trainer = KeypointTrainer(DeepLabKeypointsConfig(learning_rate=1e-3, learning_rate_drops=(2, 4)),
                              GarmentCategory.PANTS)
    assert [trainer.learning_rate(e) for e in range(5)] == pytest.approx([1e-3, 1e-3, 1e-4, 1e-4, 1e-5])
    trainer.start_epoch(3)
    assert [g["lr"] for g in trainer.optimizer.param_groups] == pytest.approx([1e-4])
    with pytest.raises(ConfigError, match="learning_rate_drops"):
        DeepLabKeypointsConfig(learning_rate_drops=(0,))


def _dataset(path):
    from garmentfw.camera import world_to_pixel

    rgb, mask, labels, episodes = [], [], [], []
    for i, angle in enumerate((0.0, 0.3, -0.3, 0.6, 1.0, -1.0)):
        obs = garment_observation("long_sleeve", rotation_rad=angle, shift_m=(0.02 * i, 0.0))
        names = KeypointTrainer(DeepLabKeypointsConfig(), GarmentCategory.LONG_SLEEVE).names
        world = np.stack([obs.state.keypoints[n] for n in names])
        rgb.append(obs.rgb), mask.append(obs.mask), episodes.append(f"e{i // 2}")
        labels.append(world_to_pixel(obs.camera, world))
    np.savez_compressed(path, rgb=np.stack(rgb), mask=np.stack(mask),
                        keypoints_px=np.stack(labels).astype(np.float32), names=np.array(names),
                        episode_ids=np.array(episodes), step_index=np.zeros(6, np.int32),
                        coverage=np.ones(6, np.float32))
    return path


def test_training_logs_each_epoch_and_its_checkpoint_loads_into_the_detector(tmp_path):
    from garmentfw_deeplab_keypoints.train import split_by_episode, train_keypoints

    data = _dataset(tmp_path / "long_sleeve.npz")
    train, held = split_by_episode(np.array(["e0", "e0", "e1", "e1", "e2", "e2"]), 3)
    assert list(held) == [4, 5] and list(train) == [0, 1, 2, 3]
    config = DeepLabKeypointsConfig(epochs=2, batch_size=2)
    result = train_keypoints(data, tmp_path / "run", config, holdout_every=3)
    rows = [json.loads(line) for line in (tmp_path / "run" / "train_log.jsonl").read_text().splitlines()]
    assert [r["epoch"] for r in rows] == [1, 2] and rows[-1]["train_images"] == 4
    assert result["images"] == 2 and set(result["error_px"]) == set(config_names())
    assert 0.0 <= result["within_5px"] <= 1.0 and result["mean_error_px"] >= 0.0
    detector = DeepLabKeypointDetector(DeepLabKeypointsConfig(
        checkpoint=str(tmp_path / "run" / "checkpoints" / "final")))
    trained = detector.trainer(GarmentCategory.LONG_SLEEVE).network.state_dict()
    saved = KeypointTrainer(config, GarmentCategory.LONG_SLEEVE)  # fresh: differs from trained
    name = next(k for k in trained if k.endswith("weight"))
    assert not np.allclose(trained[name].numpy(), saved.network.state_dict()[name].numpy())
    assert_shipped_half_precision_gives_the_same_maps(tmp_path, data)


def assert_shipped_half_precision_gives_the_same_maps(tmp_path, data):
    from garmentfw_deeplab_keypoints.measure import measure
    from garmentfw_deeplab_keypoints.ship import ship_run

    from garmentfw.errors import CheckpointError
    from garmentfw.learning import load_checkpoint

    (folder,) = ship_run(tmp_path / "run", tmp_path / "shipped")
    shipped = load_checkpoint(folder, load_buffer=False)
    assert not shipped.learner.optimizer and (folder / "train_log.jsonl").is_file()
    assert {t.dtype for t in shipped.learner.weights.values() if t.is_floating_point()} == {torch_half()}
    images = np.load(data)["rgb"][:2]
    maps = [DeepLabKeypointDetector(DeepLabKeypointsConfig(checkpoint=str(path))).trainer(
        GarmentCategory.LONG_SLEEVE).heatmaps(images) for path in (folder.parent, tmp_path / "run" /
                                                                    "checkpoints" / "final")]
    assert np.abs(maps[0] - maps[1]).max() < 0.01
    result = measure(str(folder.parent), str(data), holdout_every=3)
    assert result["images"] == 2 and result["episodes"] == 1
    assert set(result["within_5px"]) == set(config_names()) and result["mean_error_px"] >= 0.0
    with pytest.raises(CheckpointError, match="no checkpoints/final"):
        ship_run(tmp_path / "shipped", tmp_path / "again")
    from garmentfw_deeplab_keypoints.plots import plot_detectors

    png = plot_detectors(str(folder.parent), [data], tmp_path / "detectors.png", images=2, holdout_every=3)
    assert png.read_bytes()[:4] == b"\x89PNG" and png.stat().st_size > 10_000


def torch_half():
    import torch

    return torch.float16


def test_a_stopped_training_resumes_exactly_and_a_used_folder_is_refused(tmp_path):
    from garmentfw_deeplab_keypoints.train import train_keypoints

    from garmentfw.errors import ConfigError
    from garmentfw.learning import load_checkpoint

    data = _dataset(tmp_path / "long_sleeve.npz")
    four = DeepLabKeypointsConfig(epochs=4, batch_size=2)
    train_keypoints(data, tmp_path / "straight", four, holdout_every=3, checkpoint_every=2)
    train_keypoints(data, tmp_path / "stopped", DeepLabKeypointsConfig(epochs=2, batch_size=2),
                    holdout_every=3, checkpoint_every=2)  # stops after its checkpoint at 2
    with pytest.raises(ConfigError, match="--resume"):
        train_keypoints(data, tmp_path / "stopped", four, holdout_every=3)
    train_keypoints(data, tmp_path / "stopped", four, holdout_every=3, checkpoint_every=2, resume=True)

    def final(run):
        return load_checkpoint(tmp_path / run / "checkpoints" / "final" / "long_sleeve").learner.weights

    straight, resumed = final("straight"), final("stopped")
    assert all(np.array_equal(straight[k].numpy(), resumed[k].numpy()) for k in straight)
    logs = [(tmp_path / run / "train_log.jsonl").read_text() for run in ("straight", "stopped")]
    assert logs[0] == logs[1] and len(logs[0].splitlines()) == 4


def config_names():
    from garmentfw_deeplab_keypoints import KEYPOINTS

    return KEYPOINTS[GarmentCategory.LONG_SLEEVE]


def test_apsnet_aom_takes_its_shoulders_from_the_detector_with_one_override(tmp_path):
    from garmentfw_deeplab_keypoints.train import train_keypoints

    from garmentfw.config import build
    from garmentfw.config.recipes import compose_recipe
    from garmentfw.spatial import shoulder_keypoints

    train_keypoints(_dataset(tmp_path / "long_sleeve.npz"), tmp_path / "run",
                    DeepLabKeypointsConfig(epochs=1, batch_size=3), holdout_every=3)
    final = tmp_path / "run" / "checkpoints" / "final"
    node = compose_recipe("config", ["policy=apsnet", "policy.keypoint_source=deeplab",
                                     f"policy.keypoint_checkpoint={final}"]).policy
    policy = build(ComponentKind.POLICY, node)
    obs = garment_observation("long_sleeve", rotation_rad=0.4, shift_m=(0.05, 0.02))
    detector = DeepLabKeypointDetector(DeepLabKeypointsConfig(checkpoint=str(final)))
    expected = shoulder_keypoints(detector.detect(obs, GarmentCategory.LONG_SLEEVE))
    got = policy.shoulders_px(obs)
    assert (got is None and expected is None) or np.allclose(got, expected)
    assert policy.act(obs).kind is not None


def test_the_pipeline_takes_a_whole_detector_node_and_names_a_misspelt_field():
    from garmentfw.config import build
    from garmentfw.config.recipes import compose_recipe

    def policy(node):
        return build(ComponentKind.POLICY, compose_recipe("unfold_fold", [f"policy.keypoints={node}"]).policy)

    pipeline = policy("{name: deeplab, checkpoint: somewhere, min_confidence: 0.2}")
    assert isinstance(pipeline.detector, DeepLabKeypointDetector)
    assert pipeline.detector.config.checkpoint == "somewhere"
    assert pipeline.detector.config.min_confidence == 0.2
    with pytest.raises(ConfigError, match="'chekpoint' is not a field of keypoint detector 'deeplab'"):
        policy("{name: deeplab, chekpoint: cpu}")


@pytest.fixture(scope="module")
def sapien_sim():
    simulator = pytest.importorskip("garmentfw_sapien_cloth.simulator").SapienClothSimulator()
    yield simulator
    simulator.close()


@pytest.mark.parametrize("category", ["long_sleeve", "pants", "skirt"])
def test_the_shipped_detector_finds_a_flat_test_garments_keypoints(sapien_sim, category):
    from garmentfw_deeplab_keypoints import KEYPOINTS

    from garmentfw.camera import world_to_pixel
    from garmentfw.tasks.config import StoredTasksConfig
    from garmentfw.tasks.sampler import StoredTaskSampler

    obs = sapien_sim.reset(StoredTaskSampler(StoredTasksConfig(category=category, flat=True))[0])
    kind = GarmentCategory(category)
    found = DeepLabKeypointDetector(DeepLabKeypointsConfig(checkpoint="cpu")).detect(obs, kind)
    truth = name_by_side({n: np.asarray(p) for n, p in obs.state.keypoints.items() if n in KEYPOINTS[kind]})
    assert set(found) == set(KEYPOINTS[kind])
    errors = {n: float(np.linalg.norm(found[n] - world_to_pixel(obs.camera, truth[n]))) for n in found}
    assert max(errors.values()) < 5.0, errors
