"""The heuristic folder: the paper's fold steps from keypoints, on any pose, run on the fake simulator."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw import registry
from garmentfw.camera import world_to_pixel
from garmentfw.errors import ConfigError
from garmentfw.folding import HeuristicFolder, HeuristicFolderConfig
from garmentfw.primitives import FoldStep
from garmentfw.registry import ComponentKind
from garmentfw.testing import FakeSimulator
from garmentfw.types import GarmentCategory, GarmentSpec, PrimitiveKind, TaskSpec

SHIRT = {"left_sleeve": (-0.55, 0.15), "right_sleeve": (0.55, 0.15), "left_shoulder": (-0.22, 0.30),
         "right_shoulder": (0.22, 0.30), "left_bottom": (-0.22, -0.30), "right_bottom": (0.22, -0.30)}
PANTS = {"left_waist": (-0.2, 0.45), "right_waist": (0.2, 0.45), "left_bottom": (-0.25, -0.45),
         "right_bottom": (0.25, -0.45)}


def _world(points, angle=0.0, shift=(0.0, 0.0)):
    c, s = np.cos(angle), np.sin(angle)
    return {k: np.array([c * x - s * y + shift[0], s * x + c * y + shift[1], 0.01])
            for k, (x, y) in points.items()}


@pytest.fixture(scope="module")
def observation():
    task = TaskSpec(task_id="fake/0", seed=3, garment=GarmentSpec(GarmentCategory.TOWEL, "fake"))
    return FakeSimulator().reset(task)


def test_long_sleeve_sleeves_in_then_bottom_to_the_shoulders(observation):
    folder = registry.build(ComponentKind.FOLDER, "heuristic")
    assert isinstance(folder, HeuristicFolder)
    kp = _world(SHIRT)
    sleeves, half = folder.plan(observation, kp, GarmentCategory.LONG_SLEEVE)
    assert sleeves.kind is half.kind is PrimitiveKind.FOLD_STEP
    assert np.allclose(sleeves.picks_world, [kp["left_sleeve"], kp["right_sleeve"]])
    # 0.35 of the way down the side line, a quarter of the shoulder width (0.44 m) inside
    assert np.allclose(sleeves.places_world[:, :2], [[-0.22 + 0.11, 0.09], [0.22 - 0.11, 0.09]])
    assert np.allclose(half.picks_world, [kp["left_bottom"], kp["right_bottom"]])
    assert np.allclose(half.places_world, [kp["left_shoulder"], kp["right_shoulder"]])
    assert np.allclose(half.picks_pixel, world_to_pixel(observation.camera, half.picks_world))
    assert set(half.arms) == {"left", "right"} and half.info["step"] == "bottom_to_top"


def test_the_plan_turns_with_the_garment(observation):
    folder = HeuristicFolder()
    angle, shift = 2.0, (0.05, -0.04)
    straight = folder.plan(observation, _world(PANTS), GarmentCategory.PANTS)
    turned = folder.plan(observation, _world(PANTS, angle, shift), GarmentCategory.PANTS)
    c, s = np.cos(angle), np.sin(angle)
    for a, b in zip(straight, turned, strict=True):
        moved = a.places_world[:, :2] @ np.array([[c, s], [-s, c]]) + shift
        assert np.allclose(moved, b.places_world[:, :2])


def test_pants_left_onto_right_then_the_waist_three_quarters_down(observation):
    halves, waist = HeuristicFolder().plan(observation, _world(PANTS), GarmentCategory.PANTS)
    assert np.allclose(halves.places_world[:, :2], [PANTS["right_waist"], PANTS["right_bottom"]])
    assert np.allclose(waist.picks_world[:, :2], [[0.0, 0.45], [0.2, 0.45]])
    assert np.allclose(waist.places_world[:, :2], [[0.0, 0.45 - 0.675], [0.2, 0.45 - 0.675]])
    skirt = HeuristicFolder(HeuristicFolderConfig(lower_fold_fraction=0.5)).plan(
        observation, _world(PANTS), GarmentCategory.SKIRT)
    assert np.allclose(skirt[1].places_world[:, 1], 0.0)


def test_each_step_says_the_reach_it_needs_of_its_arms(observation):
    # the fake's arms at x = -+0.765 m: a shirt's folds stay on each arm's side
    sleeves, half = HeuristicFolder().plan(observation, _world(SHIRT), GarmentCategory.LONG_SLEEVE)
    assert sleeves.arms == ("left", "right")
    assert sleeves.info["reach_needed_m"] == pytest.approx(np.hypot(0.765 - 0.11, 0.09), abs=1e-4)
    assert half.info["reach_needed_m"] == pytest.approx(np.hypot(0.765 - 0.22, 0.30), abs=1e-4)
    # the pants' left half carried onto the right: each arm crosses the centre line
    halves, _ = HeuristicFolder().plan(observation, _world(PANTS), GarmentCategory.PANTS)
    assert halves.info["reach_needed_m"] == pytest.approx(np.hypot(0.765 + 0.25, 0.45), abs=1e-4)
    assert halves.info["reach_needed_m"] > 0.85  # beyond a UR5


def test_missing_keypoints_and_other_categories_fail_in_one_line(observation):
    partial = {k: v for k, v in _world(SHIRT).items() if k != "right_bottom"}
    with pytest.raises(ConfigError, match="missing \\['right_bottom'\\]"):
        HeuristicFolder().plan(observation, partial, GarmentCategory.LONG_SLEEVE)
    with pytest.raises(ConfigError, match="no folding heuristic for towel"):
        HeuristicFolder().plan(observation, _world(SHIRT), GarmentCategory.TOWEL)


def test_the_fold_steps_run_on_the_fake_simulator(observation):
    sim = FakeSimulator()
    task = TaskSpec(task_id="fake/0", seed=3, garment=GarmentSpec(GarmentCategory.TOWEL, "fake"))
    first = sim.reset(task)
    state = first.state
    assert state is not None
    start = state.particle_positions[:, :2]
    centred = start - start.mean(0)
    u, v = np.linalg.svd(centred, full_matrices=False)[2]  # the grid's own axes
    corner = {name: int(np.argmax(centred @ (su * u + sv * v))) for name, (su, sv) in {
        "left_waist": (-1, 1), "right_waist": (1, 1), "left_bottom": (-1, -1),
        "right_bottom": (1, -1)}.items()}
    keypoints = {name: state.particle_positions[i] for name, i in corner.items()}
    steps = HeuristicFolder().plan(first, keypoints, GarmentCategory.SKIRT)
    nearest = [corner["left_waist"], corner["left_bottom"]]
    result = FoldStep().execute(sim, steps[0])
    after = result.observation.state
    assert result.reachable and after is not None
    shift = after.particle_positions[nearest, :2] - start[nearest]  # the grasped corners moved
    planned = steps[0].places_world[:, :2] - steps[0].picks_world[:, :2]  # by the planned carry
    assert np.allclose(shift, planned, atol=0.02), (shift, planned)
