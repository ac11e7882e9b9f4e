"""The picker rig (``sim.rig=pickers``) beside the UR5 rig: same masks, free reach, no joints."""

from __future__ import annotations

import numpy as np
import pytest
from garmentfw_sapien_cloth.config import RigKind, SapienClothConfig
from garmentfw_sapien_cloth.simulator import SapienClothSimulator

from garmentfw.errors import ConfigError, UnreachableError
from garmentfw.garments import build_mesh, default_spec
from garmentfw.primitives import OnUnreachable, PickPlace, PickPlaceConfig
from garmentfw.testing import check_simulator
from garmentfw.types import PrimitiveAction, PrimitiveKind, TaskSpec


def flat_towel() -> TaskSpec:
    spec = default_spec("towel")
    return TaskSpec(task_id="towel/flat/0", seed=0, garment=spec,
                    initial_positions=build_mesh(spec).rest_positions)


def pickers_sim() -> SapienClothSimulator:
    return SapienClothSimulator(SapienClothConfig(rig=RigKind.PICKERS))


@pytest.fixture(scope="module")
def both():
    sims = {"ur5": SapienClothSimulator(), "pickers": pickers_sim()}
    yield sims
    for sim in sims.values():
        sim.close()


def test_the_picker_rig_passes_the_simulator_checks():
    check_simulator(pickers_sim, flat_towel())


def test_both_rigs_give_the_same_masks_and_pickers_have_no_joints(both):
    ur5, pickers = (both[k].reset(flat_towel()) for k in ("ur5", "pickers"))
    # bases and reach: the spatial action masks are the same; each observation names its rig
    assert [(a.name, a.position_m, a.yaw_rad, a.reach_m) for a in ur5.arms] == \
        [(a.name, a.position_m, a.yaw_rad, a.reach_m) for a in pickers.arms]
    assert {a.robot for a in ur5.arms} == {"ur5"} and {a.robot for a in pickers.arms} == {"pickers"}
    assert all(np.array_equal(ur5.reach_maps[a], pickers.reach_maps[a]) for a in ur5.reach_maps)
    np.testing.assert_array_equal(ur5.mask, pickers.mask)  # the observation camera sees no rig
    assert len(ur5.joint_positions["left"]) == 6 and pickers.joint_positions == {}
    tips = both["pickers"].gripper_positions()
    assert set(pickers.link_poses) == {"left/picker", "right/picker"}
    np.testing.assert_allclose(pickers.link_poses["left/picker"][:3, 3], tips["left"])
    view = both["pickers"].render_view()
    assert view.shape == (480, 640, 3) and view.std() > 5  # the pickers are drawn in pictures


def test_a_pick_place_beyond_the_ur5s_reach_succeeds_with_pickers(both):
    # from the towel's far corner to 0.55 m along +y: about 0.94 m from either base, past the
    # UR5's 0.82 m, within the table; the free picker carries it there
    pick = np.array([[0.0, 0.12, 0.0]])
    place = np.array([[0.0, 0.55, 0.0]])
    action = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=pick, places_world=place)
    for name in ("ur5", "pickers"):
        both[name].reset(flat_towel())
    flagged = PickPlace(PickPlaceConfig(on_unreachable=OnUnreachable.FLAG))
    assert flagged.execute(both["ur5"], action).reachable is False
    with pytest.raises(UnreachableError):
        both["ur5"].move({"right": place[0] + [0, 0, 0.1]}, speed_m_s=0.5)
    sim = both["pickers"]
    before = sim.state().particle_positions
    grabbed = int(np.argmin(np.linalg.norm(before[:, :2] - pick[0, :2], axis=1)))
    result = flagged.execute(sim, action)
    assert result.reachable is not False
    moved = sim.state().particle_positions[grabbed]
    assert np.linalg.norm(moved[:2] - place[0, :2]) < 0.05 and moved[1] > 0.45


def test_an_unknown_rig_is_one_line():
    with pytest.raises(ConfigError, match=r"sim\.rig = 'crane'; use ur5 or pickers"):
        SapienClothConfig(rig="crane")
