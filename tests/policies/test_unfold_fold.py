"""The unfold-then-fold policy on the fake simulator: unfolding, the hand-over, the fold steps."""

from __future__ import annotations

import json

import numpy as np
import pytest

from garmentfw import registry
from garmentfw.config.recipes import compose_recipe
from garmentfw.hooks import hookimpl, manager
from garmentfw.registry import ComponentFactory
from garmentfw.rollout.runner import run_recipe
from garmentfw.types import PrimitiveAction, PrimitiveKind

FAKE = ["sim=fake", "task=fake", "episodes=2", "num_workers=1", "recorder=none",
        "policy.category=towel", "policy@policy.unfold=random", "policy.folder={name: corners}"]


class CornerFolder:
    """Folds a towel's top edge onto its bottom edge (a test folder)."""

    def plan(self, observation, keypoints_world, category):
        from garmentfw.folding import require_keypoints

        tl, tr, bl, br = require_keypoints(keypoints_world, ("top_left", "top_right", "bottom_left",
                                                             "bottom_right"), category)
        picks, places = np.stack([tl, tr]), np.stack([bl, br])
        return [PrimitiveAction(kind=PrimitiveKind.FOLD_STEP, picks_world=picks, places_world=places,
                                info={"step": "top_to_bottom"})]


class OracleDetector:
    """A 'detector' that finds the simulator's own keypoints (a test detector)."""

    def detect(self, observation, category):
        from garmentfw.camera import world_to_pixel

        return {n: world_to_pixel(observation.camera, np.asarray(p))
                for n, p in observation.state.keypoints.items()}


class HalfBlindDetector(OracleDetector):
    """Finds all but the top-left keypoint (as a detector below its confidence would)."""

    def detect(self, observation, category):
        return {k: v for k, v in super().detect(observation, category).items() if k != "top_left"}


class ArmlessSimulator:
    """The fake simulator whose arms reach nothing (``ReachabilityAware``)."""

    def __new__(cls, config=None):
        from garmentfw.testing import FakeSimulator

        class Armless(FakeSimulator):
            def reachable(self, paths):
                return {arm: False for arm in paths}

        return Armless(config)


class ThirdParty:
    @hookimpl
    def garmentfw_register_simulators(self):
        from garmentfw.testing.fake_sim import FakeSimulatorConfig

        return {"armless": ComponentFactory(target=ArmlessSimulator, config=FakeSimulatorConfig,
                                            summary="fake, out of reach")}

    @hookimpl
    def garmentfw_register_folders(self):
        return {"corners": ComponentFactory(target=CornerFolder, summary="towel top onto bottom")}

    @hookimpl
    def garmentfw_register_keypoint_detectors(self):
        return {"oracle": ComponentFactory(target=OracleDetector, summary="privileged, as detected"),
                "half_blind": ComponentFactory(target=HalfBlindDetector, summary="misses top_left")}


@pytest.fixture(autouse=True)
def _corners():
    manager.plugin_manager().register(ThirdParty(), name="gfw_tests_corners")
    registry.reset()
    yield


def _episodes(tmp_path, *overrides):
    run_recipe(compose_recipe("unfold_fold", [*FAKE, *overrides]), tmp_path)
    return json.loads((tmp_path / "metrics.json").read_text())["episodes"]


def test_it_unfolds_for_its_step_budget_then_folds_once_and_stops(tmp_path):
    episodes = _episodes(tmp_path / "run", "policy.max_unfold_steps=2", "policy.coverage_threshold=1.0",
                         "policy.fold_below_threshold=true")
    for episode in episodes:
        assert episode["primitives"][:2] != ["fold_step", "fold_step"]
        assert episode["primitives"][2:] == ["fold_step"]  # 2 unfolding decisions, then the plan
        assert episode["stopped"].startswith("folded")


def test_a_garment_still_crumpled_after_the_budget_is_not_folded(tmp_path):
    episodes = _episodes(tmp_path / "run", "policy.max_unfold_steps=2", "policy.coverage_threshold=1.0")
    for episode in episodes:
        assert "fold_step" not in episode["primitives"] and episode["steps"] == 2
        assert episode["stopped"].startswith("not folded: coverage") and "below 1.0" in episode["stopped"]


def test_a_flat_enough_garment_is_folded_at_once(tmp_path):
    (episode, _) = _episodes(tmp_path / "run", "policy.coverage_threshold=0.0")
    assert episode["primitives"] == ["fold_step"] and episode["steps"] == 1


def test_fold_eval_compares_each_final_state_with_its_folded_target(tmp_path):
    from garmentfw.cli.main import main
    from garmentfw.folding import FOLD_SUCCESS_M, folded_target
    from garmentfw.folding.evaluation import evaluate_folds
    from garmentfw.metrics import particle_distance
    from garmentfw.primitives import FoldStep
    from garmentfw.record import iter_episodes
    from garmentfw.testing import FakeSimulator

    _episodes(tmp_path / "run", "policy.coverage_threshold=0.0", "recorder=mcap")
    (result,) = evaluate_folds([f"corners={tmp_path / 'run'}"])
    assert result.episodes == 2 and len(result.per_episode) == 2
    for episode, (task_id, distance, ok) in zip(iter_episodes(tmp_path / "run", frames=False),
                                                result.per_episode, strict=True):
        target = folded_target(FakeSimulator(), episode.meta.task, CornerFolder(), FoldStep())
        final = episode.steps[-1].after.state.particle_positions
        assert task_id == episode.meta.task.task_id
        assert distance == pytest.approx(particle_distance(final, target.positions))
        assert ok is (distance < FOLD_SUCCESS_M)
    assert result.success.mean == sum(ok for *_, ok in result.per_episode) / 2
    assert result.reachable_targets == 2
    # against the ideal fold too: a mask IoU and an aligned distance for every episode
    assert result.ideal_iou is not None and 0.0 <= result.ideal_iou.mean <= 1.0
    assert result.ideal_distance_m is not None and result.ideal_distance_m.mean >= 0.0
    assert result.ideal_success is not None and 0.0 <= result.ideal_success.mean <= 1.0
    assert main(["fold-eval", f"x={tmp_path / 'nothing'}"]) != 0


def test_detected_keypoints_plan_the_fold_and_are_recorded_with_their_source(tmp_path):
    from mcap.reader import make_reader

    (episode, _) = _episodes(tmp_path / "run", "policy.coverage_threshold=0.0", "recorder=mcap",
                             "policy.keypoints={name: oracle}")
    assert episode["primitives"] == ["fold_step"]
    with open(tmp_path / "run" / "episodes" / "episode_0000.mcap", "rb") as stream:
        labels = [m.data for _, c, m in make_reader(stream).iter_messages(topics=["/garment/keypoints"])]
    detected = [data for data in labels if b"(oracle)" in data]
    assert len(detected) == 1 and b"top_left (oracle)" in detected[0]
    assert sum(b"(privileged)" in data for data in labels) == 2  # before and after the fold


def test_a_keypoint_the_detector_misses_ends_that_episode_unfolded_not_the_run(tmp_path):
    episodes = _episodes(tmp_path / "run", "policy.max_unfold_steps=1", "policy.coverage_threshold=1.0",
                         "policy.fold_below_threshold=true", "policy.keypoints={name: half_blind}")
    assert len(episodes) == 2
    for episode in episodes:
        assert "fold_step" not in episode["primitives"] and episode["steps"] == 1
        assert episode["stopped"].startswith("not folded") and "top_left" in episode["stopped"]


def test_a_target_the_arms_cannot_make_counts_as_a_failed_fold(tmp_path):
    from garmentfw.folding.evaluation import evaluate_folds, fold_table

    _episodes(tmp_path / "run", "policy.coverage_threshold=0.0", "recorder=mcap")
    from omegaconf import OmegaConf

    config = OmegaConf.load(tmp_path / "run" / "config.yaml")
    config.sim.name = "armless"
    OmegaConf.save(config, tmp_path / "run" / "config.yaml")
    (result,) = evaluate_folds([f"far={tmp_path / 'run'}"])
    assert result.reachable_targets == 0 and result.success.mean == 0.0
    assert fold_table([result]).splitlines()[-1].endswith("| 0 |")
