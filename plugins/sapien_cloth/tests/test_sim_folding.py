"""The heuristic folds on the SAPIEN cloth: a flat long sleeve folded to its target."""

from __future__ import annotations

import numpy as np
import pytest
from garmentfw_sapien_cloth.simulator import SapienClothSimulator

from garmentfw.folding import FOLD_SUCCESS_M, HeuristicFolder, fold_success, folded_target
from garmentfw.metrics import coverage
from garmentfw.primitives import FoldStep
from garmentfw.tasks import make_task


@pytest.fixture(scope="module")
def sim():
    simulator = SapienClothSimulator()
    yield simulator
    simulator.close()


def test_a_flat_long_sleeve_folds_in_two_reachable_steps_to_less_than_half_its_area(sim):
    task = make_task("long_sleeve", "test", 0)
    outcome = folded_target(sim, task, HeuristicFolder(), FoldStep())
    assert [s.info["step"] for s in outcome.steps] == ["sleeves_in", "bottom_to_top"]
    assert outcome.reachable == (True, True)
    folded = outcome.observation
    assert folded.target is not None
    share = coverage(folded.mask, folded.camera, folded.target.flat_area_m2)
    assert 0.3 < share < 0.55, share  # sleeves in, then in half (0.47 on this task): under half
    assert float(outcome.positions[:, 2].max()) < 0.12  # lying down, not hanging
    flat = np.asarray(folded.target.particle_positions)
    assert fold_success(outcome.positions, outcome.positions) == (0.0, True)
    distance, success = fold_success(flat, outcome.positions)
    assert not success and distance > 5 * FOLD_SUCCESS_M  # the flat garment is far from folded


def test_the_picker_rig_folds_a_flat_long_sleeve_close_to_its_ideal_fold():
    from garmentfw_sapien_cloth.config import RigKind, SapienClothConfig

    from garmentfw.folding.evaluation import ideal_of_task, ideal_target
    from garmentfw.garments import build_mesh
    from garmentfw.types import TaskSpec

    task = make_task("long_sleeve", "test", 0)
    mesh = build_mesh(task.garment)
    flat_task = TaskSpec(task_id="flat", seed=0, garment=task.garment, initial_positions=mesh.rest_positions)
    pickers = SapienClothSimulator(SapienClothConfig(rig=RigKind.PICKERS))
    try:
        outcome = folded_target(pickers, flat_task, HeuristicFolder(), FoldStep(),
                                flat_positions=mesh.rest_positions)
        ideal = ideal_target(pickers.reset(flat_task), outcome.steps, thickness_m=mesh.layer_gap_m)
        # the same from any observation of the task (its target's pose and keypoints), unsimulated
        crumpled = pickers.reset(task)
        np.testing.assert_allclose(ideal_of_task(crumpled, task, HeuristicFolder()).positions,
                                   ideal.positions, atol=1e-5)
    finally:
        pickers.close()
    folded, flat = ideal.score(outcome.positions), ideal.score(mesh.rest_positions)
    # measured: IoU 0.87 and 0.040 m folded; the flat garment 0.46 and 0.15 m
    assert folded.success and folded.iou > 0.8 and folded.distance_m < 0.06
    assert not flat.success and flat.iou < 0.55 and flat.distance_m > 0.1
