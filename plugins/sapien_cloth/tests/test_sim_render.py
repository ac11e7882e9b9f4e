"""Scene, rendering, kinematics and reachability of the SAPIEN cloth simulator (real SAPIEN)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from garmentfw_sapien_cloth.config import ArmsConfig, SapienClothConfig
from garmentfw_sapien_cloth.robot.kinematics import PARK_Q, ArmKinematics
from garmentfw_sapien_cloth.scene import ClothScene
from garmentfw_sapien_cloth.shaders import lean_shader_dir
from garmentfw_sapien_cloth.simulator import VIEW, SapienClothSimulator

from garmentfw.camera import pixel_to_world, world_to_pixel
from garmentfw.garments import build_mesh, default_spec
from garmentfw.garments.raster import rasterize_triangles
from garmentfw.spatial import reach_map
from garmentfw.testing import check_observation
from garmentfw.types import TaskSpec


@pytest.fixture(scope="module")
def sim():
    simulator = SapienClothSimulator(SapienClothConfig(crumple=False))
    yield simulator
    simulator.close()


def flat_task(category: str = "long_sleeve", *, seed: int = 0, shift=(0.0, 0.0, 0.0)) -> TaskSpec:
    spec = default_spec(category)
    rest = build_mesh(spec).rest_positions + np.asarray(shift, np.float32)
    return TaskSpec(task_id=f"{category}/flat/{seed}", seed=seed, garment=spec,
                    initial_positions=rest)


def projected_mask(observation) -> np.ndarray:
    mesh = build_mesh(default_spec("long_sleeve"))
    pixels = world_to_pixel(observation.camera, observation.state.particle_positions)
    return rasterize_triangles(pixels, mesh.triangles, observation.mask.shape)


def test_bare_table_depth_is_camera_height(sim):
    observation = sim.reset(flat_task(shift=(10.0, 0.0, 0.0)))  # cloth far outside the view
    assert not observation.mask.any()
    height = sim.config.camera.height_m
    np.testing.assert_allclose(observation.depth, height, atol=1e-4)


def test_flat_mask_matches_projected_particles_and_target(sim):
    observation = sim.reset(flat_task())
    rendered = int(observation.mask.sum())
    projected = int(projected_mask(observation).sum())
    assert abs(rendered - projected) <= 0.03 * projected
    assert abs(rendered - int(observation.target.mask.sum())) <= 0.03 * projected
    # the cloth lies on the table: its depth is the camera height minus the layer heights
    cloth_depth = observation.depth[observation.mask]
    assert cloth_depth.min() > 2.0 - 0.03 and cloth_depth.max() < 2.0


def _folded() -> np.ndarray:
    """The long sleeve folded: the left half laid over the right, lifted, with noise."""
    rng = np.random.default_rng(3)
    folded = build_mesh(default_spec("long_sleeve")).rest_positions.copy()
    left = folded[:, 0] < 0
    folded[left, 0] *= -1.0
    folded[left, 2] += 0.03
    folded[:, 2] += rng.uniform(0.0, 0.02, len(folded)).astype(np.float32)
    return folded


def test_crumpled_mask_matches_projected_particles(sim):
    task = dataclasses.replace(flat_task(), initial_positions=_folded())
    observation = sim.reset(task)
    rendered = int(observation.mask.sum())
    projected = int(projected_mask(observation).sum())
    assert abs(rendered - projected) <= 0.03 * projected


def test_lean_shaders_draw_the_default_mask_and_depth(sim):
    assert lean_shader_dir().endswith("garmentfw_lean")  # built, not the fallback
    observation = sim.reset(dataclasses.replace(flat_task(), initial_positions=_folded()))
    scene = ClothScene(table_size_m=(sim.config.table_width_m, sim.config.table_depth_m),
                       arm_bases={}, cameras={"lean": sim.camera, "default": sim.camera},
                       lean_cameras=("lean",))
    try:
        scene.set_cloth_mesh(build_mesh(default_spec("long_sleeve")).triangles,
                             np.array([0.2, 0.6, 0.3]))
        scene.set_cloth_vertices(observation.state.particle_positions)
        lean, default = scene.take("lean"), scene.take("default")
    finally:
        scene.close()
    assert default.cloth_mask.sum() > 500
    np.testing.assert_array_equal(lean.cloth_mask, default.cloth_mask)
    np.testing.assert_array_equal(lean.depth, default.depth)
    changed = np.abs(lean.rgb.astype(int) - default.rgb).max(axis=2) > 5
    assert changed.mean() < 0.01  # the same shading, up to some edge pixels


def test_same_seed_same_images_other_seed_other_colour(sim):
    a = sim.reset(flat_task(seed=5))
    b = sim.reset(flat_task(seed=5))
    np.testing.assert_array_equal(a.rgb, b.rgb)
    np.testing.assert_array_equal(a.depth, b.depth)
    np.testing.assert_array_equal(a.mask, b.mask)
    c = sim.reset(flat_task(seed=6))
    colour_a = a.rgb[a.mask].mean(axis=0)
    colour_c = c.rgb[c.mask].mean(axis=0)
    assert np.abs(colour_a - colour_c).max() > 5.0


def test_observation_fields(sim):
    observation = sim.reset(flat_task())
    assert observation.rgb.shape == (128, 128, 3) and observation.depth.dtype == np.float32
    assert set(observation.joint_positions) == {"left", "right"}
    assert set(observation.state.keypoints) >= {"left_shoulder", "right_shoulder"}
    assert observation.target is not None and observation.target.mask.shape == (128, 128)


def test_parked_arms_stay_off_the_workspace_and_show_in_the_view(sim):
    sim.reset(flat_task())
    sim.scene.set_joint_positions({arm: PARK_Q for arm in sim.arms})
    top = sim.scene.take("top", with_arms=True)
    rows, cols = np.nonzero(top.arm_mask)
    world = pixel_to_world(sim.camera, np.stack([rows, cols], 1).astype(float))
    assert np.all(np.abs(world[:, 0]) > 0.65)  # only the fixed bases, at the image edges
    assert not (top.arm_mask & top.cloth_mask).any()
    assert sim.scene.take(VIEW, with_arms=True).arm_mask.sum() > 1000


def test_ik_follows_a_path_within_limits():
    arm = ArmKinematics((0.765, 0.0, 0.0), np.pi)
    path = np.linspace([0.3, -0.2, 0.03], [0.2, 0.3, 0.6], 30)
    q, ok = arm.solve_path(path)
    assert ok.all()
    assert np.all(q >= arm.lower - 1e-9) and np.all(q <= arm.upper + 1e-9)
    tips = np.array([arm.tip_pose(qi)[0] for qi in q])
    assert np.abs(tips - path).max() < 0.005
    assert np.abs(np.diff(q, axis=0)).max() < 0.3  # a continuous joint trajectory
    assert arm.tip_pose(q[0])[1][2] < -0.99  # tool points down at the table


def test_reachability_map_matches_ik(sim):
    height = 0.03
    right = sim.reachability_map("right", height_m=height)
    left = sim.reachability_map("left", height_m=height)
    assert right.shape == (128, 128)
    assert right[:, 100].all() and not right[:, 0].any()  # near its base, not across the table
    rows, cols = np.mgrid[0:128, 0:128]
    table = pixel_to_world(sim.camera, np.stack([rows, cols], -1).astype(float))
    central = np.linalg.norm(table[..., :2], axis=-1) < 0.4
    assert (left | right)[central].all()  # together they cover the middle of the table
    assert (left & right)[central].mean() > 0.2  # where a fling can use both
    assert np.array_equal(left, right[:, ::-1])  # mirror-symmetric rig
    rng = np.random.default_rng(0)
    pixels = rng.integers(0, 128, (25, 2))
    arm = sim.kinematics["right"]
    base = arm.base.translation[:2]
    r_min, r_max = sim.reach_interval("right", height)
    margin = sim.config.reach_margin_m
    for row, col in pixels:
        point = pixel_to_world(sim.camera, np.array([row, col], float))
        distance = np.linalg.norm(point[:2] - base)
        point[2] = height
        if right[row, col]:  # the map holds only points the arm reaches
            assert arm.solve(point, None, iterations=150).ok, (row, col)
        if min(abs(distance - r_min - margin), abs(distance - r_max + margin)) < 0.015:
            continue  # within the sweep's resolution of the map's boundary
        assert right[row, col] == (r_min + margin <= distance <= r_max - margin), (row, col)


def test_observation_reports_the_configured_arms(sim):
    # sim.arms.base_x_m is the one source: kinematics, reach maps and Observation.arms follow it
    moved = SapienClothSimulator(SapienClothConfig(crumple=False, arms=ArmsConfig(base_x_m=0.7)))
    try:
        observation = moved.reset(flat_task("towel"))
        check_observation(observation)
        left, right = observation.arms
        assert (left.name, right.name) == moved.arms
        assert left.position_m == (-0.7, 0.0, 0.0) and right.position_m == (0.7, 0.0, 0.0)
        assert (left.yaw_rad, right.yaw_rad) == (0.0, pytest.approx(np.pi))
        for arm in observation.arms:
            np.testing.assert_allclose(moved.kinematics[arm.name].base.homogeneous,
                                       arm.world_from_base(), atol=1e-12)
            outer = [moved.reach_interval(arm.name, h)[1] for h in moved.config.reach_map_heights_m]
            assert arm.reach_m == min(outer) - moved.config.reach_margin_m
            assert 0.7 < arm.reach_m < 1.0
        # the reach disc the masks fall back on holds the exact reach map (its outer radius)
        discs = reach_map(moved.camera, observation.arms)
        for name, exact in observation.reach_maps.items():
            assert exact.any() and not (exact & ~discs[name]).any()
        # 6.5 cm nearer the centre than the default rig's (0.765 m): about 6 pixels
        inner = {name: np.flatnonzero(maps["right"][64]).min()
                 for name, maps in (("default", sim.reach_maps()), ("moved", observation.reach_maps))}
        assert 4 <= inner["default"] - inner["moved"] <= 8, inner
    finally:
        moved.close()
