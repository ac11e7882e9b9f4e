"""The SAPIEN cloth simulator under the conformance checks and the three primitives."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from garmentfw_sapien_cloth.bench import corner_move_error, corner_moves, extreme_mask_points
from garmentfw_sapien_cloth.config import SapienClothConfig
from garmentfw_sapien_cloth.simulator import SapienClothSimulator

from garmentfw.errors import UnreachableError
from garmentfw.garments import build_mesh, default_spec
from garmentfw.metrics import coverage
from garmentfw.primitives import (
    Fling,
    FoldStep,
    OnUnreachable,
    PickPlace,
    PickPlaceConfig,
)
from garmentfw.tasks import make_task
from garmentfw.testing import check_primitive, check_simulator
from garmentfw.types import PrimitiveAction, PrimitiveKind, TaskSpec


def flat_task(category: str = "towel", seed: int = 0, *, shift_x_m: float = 0.0) -> TaskSpec:
    spec = default_spec(category)
    rest = build_mesh(spec).rest_positions + np.float32([shift_x_m, 0.0, 0.0])
    return TaskSpec(task_id=f"{category}/flat/{seed}", seed=seed, garment=spec,
                    initial_positions=rest)


@pytest.fixture(scope="module")
def sim():
    simulator = SapienClothSimulator()
    yield simulator
    simulator.close()


def test_check_simulator():
    # the check grasps the cloth's largest-x particle with the first arm (left, base at -x):
    # the towel lies on the left half of the table so that this point is within its reach
    check_simulator(SapienClothSimulator, flat_task(shift_x_m=-0.3))


def test_check_primitive_pick_place():
    action = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.array([[0.1, 0.1, 0.0]]),
                             places_world=np.array([[0.2, -0.1, 0.0]]))
    check_primitive(PickPlace(), SapienClothSimulator, flat_task(), action)


def test_pick_place_brings_the_particle_within_2cm(sim):
    # 32 corner moves: folds of 20 and 15 cm, pulls of 10 cm outwards and diagonally, at
    # stiffness 0 and the task stiffness, both corners; where a point lands after the release
    # is close to chaotic (docs/simulator.md), so the bounds are on the distribution.
    # Measured with the pinch grasp, air drag, the bending that creases past a right angle and
    # 15 mm contacts: 88 % within 2 cm, median 0.7 cm, max 5.5 cm (the 10 cm pulls); the bound on
    # the share is bench unfold's target for fold_within_2cm
    errors = np.array([corner_move_error(sim, *move) for move in corner_moves()])
    assert np.mean(errors < 0.02) >= 0.85, errors
    assert np.median(errors) < 0.01, errors
    assert errors.max() < 0.06, errors


def test_pick_place_folds_stay_folded_at_task_stiffness(sim):
    # the released corner lands on the cloth piled under the picker, within 0.8 cm (measured);
    # with purely elastic bending the stiffest folds spring back open (up to 24 cm)
    errors = [corner_move_error(sim, s, sign, (-0.2, 0.0)) for s in (0.85, 0.9, 0.95)
              for sign in ((1, 1), (-1, -1))]
    assert max(errors) < 0.05, errors
    assert float(np.median(errors)) < 0.025, errors


def test_fold_step_two_arms_fold_the_sleeves_in(sim):
    observation = sim.reset(flat_task("long_sleeve"))
    keypoints = observation.state.keypoints
    picks = np.stack([keypoints["left_sleeve"], keypoints["right_sleeve"]])
    places = np.array([[-0.05, 0.0, 0.0], [0.05, 0.0, 0.0]])
    result = FoldStep().execute(sim, PrimitiveAction(
        kind=PrimitiveKind.FOLD_STEP, picks_world=picks, places_world=places))
    after = result.observation.state.keypoints
    assert np.linalg.norm(after["left_sleeve"][:2] - places[0, :2]) < 0.05
    assert np.linalg.norm(after["right_sleeve"][:2] - places[1, :2]) < 0.05
    assert result.observation.mask.sum() < 0.9 * observation.mask.sum()  # folded: less area


def test_unreachable_action_is_rejected_or_flagged(sim):
    observation = sim.reset(flat_task())
    far = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.array([[0.1, 0.0, 0.0]]),
                          places_world=np.array([[-0.65, 0.7, 0.0]]), arms=("right",))
    with pytest.raises(UnreachableError, match="right"):
        PickPlace(PickPlaceConfig(on_unreachable=OnUnreachable.ERROR)).execute(sim, far)
    flagged = PickPlace().execute(sim, far)  # flag is the default
    assert not flagged.reachable
    np.testing.assert_array_equal(flagged.observation.state.particle_positions,
                                  observation.state.particle_positions)
    with pytest.raises(UnreachableError, match="the right arm cannot"):  # the simulator refuses
        sim.move({"right": np.array([-0.65, 0.7, 0.1])}, speed_m_s=0.5)  # too, whatever the mode


def test_joint_states_follow_the_pickers(sim):
    sim.reset(flat_task())
    frames = []
    action = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.array([[0.1, 0.1, 0.0]]),
                             places_world=np.array([[0.25, -0.1, 0.0]]))
    PickPlace(PickPlaceConfig(record_frames=True)).execute(sim, action, on_frame=frames.append)
    arm = sim.kinematics["right"]
    moving = [f for f in frames if f.gripper_positions["right"][2] > 0.05]
    assert len(moving) > 5
    errors = [np.linalg.norm(arm.tip_pose(f.joint_positions["right"])[0]
                             - f.gripper_positions["right"]) for f in moving]
    assert max(errors) < 0.03  # joints sampled along the path stay on it


def test_fling_far_apart_points_raises_mean_coverage(sim):
    before, after = [], []
    for index in range(10):
        task = make_task("long_sleeve", "train", index)
        observation = sim.reset(task)
        area = observation.target.flat_area_m2
        before.append(coverage(observation.mask, observation.camera, area))
        action = PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=extreme_mask_points(observation))
        result = Fling().execute(sim, action)
        after.append(coverage(result.observation.mask, result.observation.camera, area))
    assert np.mean(after) > np.mean(before) + 0.05, (before, after)


def test_same_task_same_fling(sim):
    task = dataclasses.replace(make_task("long_sleeve", "train", 1))
    results = []
    for _ in range(2):
        observation = sim.reset(task)
        action = PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=extreme_mask_points(observation))
        results.append(Fling().execute(sim, action).observation)
    np.testing.assert_array_equal(results[0].rgb, results[1].rgb)
    np.testing.assert_array_equal(results[0].state.particle_positions,
                                  results[1].state.particle_positions)


def test_sim_config_is_registered():
    from garmentfw import registry
    from garmentfw.registry import ComponentKind

    entry = registry.get(ComponentKind.SIMULATOR, "sapien_cloth")
    assert entry.factory.config is SapienClothConfig
    assert "sim" in registry.components(ComponentKind.BENCHMARK)
    for name in ("fling", "pick_place", "fold_step"):
        assert registry.get(ComponentKind.PRIMITIVE, name).factory.build().kind.value == name


def test_registering_imports_nothing_heavy():
    import subprocess
    import sys

    code = ("import sys; from garmentfw import registry; from garmentfw.registry import "
            "ComponentKind as K; [registry.components(k) for k in K]; "
            "registry.get(K.SIMULATOR, 'sapien_cloth').factory.config(); "
            "print(sorted(m for m in ('sapien', 'numba', 'pinocchio', 'torch') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_arms_can_follow_the_actions_the_masks_allow(sim):
    # the reach maps stop reach_margin_m inside the IK boundary, so that the whole path of a
    # masked action (not only its grasp points) is within the arms' joint limits
    from garmentfw.primitives import FlingConfig, fling_plan
    from garmentfw.primitives.pick_place import carry_paths
    from garmentfw.spatial import observation_masks, sample_valid_action, transform_set

    observation = sim.reset(make_task("long_sleeve", "train", 4))
    transforms, rng = transform_set("standard"), np.random.default_rng(0)
    masks = observation_masks(transforms, observation)
    failed = {PrimitiveKind.FLING: 0, PrimitiveKind.PICK_PLACE: 0}
    for kind in failed:
        for _ in range(30):
            action = sample_valid_action(transforms, observation, masks, [kind], rng)
            if kind is PrimitiveKind.FLING:
                paths = fling_plan(FlingConfig(), *action.picks_world)
            else:
                paths = carry_paths(action.picks_world, action.places_world, PickPlaceConfig())
            ok = sim.reachable(dict(zip(action.arms, paths, strict=True)))
            failed[kind] += not all(ok.values())
    assert failed[PrimitiveKind.PICK_PLACE] == 0 and failed[PrimitiveKind.FLING] <= 1, failed
