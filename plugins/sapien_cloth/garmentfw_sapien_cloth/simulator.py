"""The SAPIEN cloth simulator: the cloth solver, a rig of two pickers and RGB-D rendering.

Implements :class:`garmentfw.core.Simulator`. The cloth solver moves the particles; each arm's
picker drives the particles it grasped along straight lines. The rig (``sim.rig``,
:mod:`garmentfw_sapien_cloth.robot.rig`) moves the pickers: two kinematic UR5s whose joints
follow the picker by IK along the same path (joint angles are part of every observation and
frame), or two free pickers that reach everywhere. The
observation camera draws the table and the cloth only: a real rig parks its arms outside the
view before taking the picture, and here the arms are simply left out of that render (they are
drawn by the view camera).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from garmentfw.camera import pixel_to_world, top_down_camera
from garmentfw.core.simulator import FrameCallback
from garmentfw.errors import GarmentfwError, SimulationError, UnreachableError
from garmentfw.timing import span
from garmentfw.types import (
    ArmBase,
    CameraModel,
    Frame,
    GarmentTarget,
    Observation,
    PrivilegedState,
    TaskSpec,
)
from garmentfw_sapien_cloth.config import CameraConfig, SapienClothConfig
from garmentfw_sapien_cloth.gripper import MeshGraph, contact_particle, pinch
from garmentfw_sapien_cloth.render import sample_cloth_rgb
from garmentfw_sapien_cloth.robot.kinematics import ArmKinematics
from garmentfw_sapien_cloth.robot.rig import Path, make_rig

__all__ = ["SapienClothSimulator", "camera_model", "look_at_camera"]

OBSERVATION = "top"
VIEW = "view"


def camera_model(config: CameraConfig) -> CameraModel:
    """The observation camera described by ``config`` (a top-down pinhole camera)."""
    camera = top_down_camera(width=config.width, height=config.height, height_m=config.height_m,
                             fovy_rad=config.fovy_rad)
    pose = np.array(camera.world_from_camera)
    pose[:2, 3] = config.offset_xy_m
    return dataclasses.replace(camera, world_from_camera=pose)


def look_at_camera(config: CameraConfig, eye: tuple[float, float, float],
                   target: tuple[float, float, float]) -> CameraModel:
    """A pinhole camera at ``eye`` looking at ``target`` (metres), image rows pointing down."""
    base = camera_model(config)
    forward = np.asarray(target, float) - np.asarray(eye, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    pose = np.eye(4)
    pose[:3, :3] = np.stack([right, down, forward], axis=1)
    pose[:3, 3] = eye
    return dataclasses.replace(base, world_from_camera=pose)


class SapienClothSimulator:
    """Garment simulator on SAPIEN 3 with the plugin's XPBD cloth solver and a two-picker rig.

    Args:
        config: Simulator settings (defaults if None).

    """

    arms: tuple[str, ...] = ("left", "right")

    def __init__(self, config: SapienClothConfig | None = None) -> None:
        from garmentfw_sapien_cloth.scene import ClothScene  # sapien is heavy: import on use

        self.config = config or SapienClothConfig()
        c = self.config
        self.camera = camera_model(c.camera)
        self.view_camera = look_at_camera(c.view_camera, c.view_camera_eye_m,
                                          c.view_camera_target_m)
        # the one source of the arms' geometry for kinematics, scene and Observation.arms;
        # the reach is filled in by arm_bases() from IK on first use
        mounts = ArmBase.facing_pair(c.arms.base_x_m, base_z_m=c.arms.base_z_m, reach_m=0.0)
        bases = {arm.name: (np.array(arm.position_m), arm.yaw_rad) for arm in mounts}
        self.kinematics = {
            name: ArmKinematics(tuple(base), yaw, tool_length_m=c.arms.tool_length_m,
                                tolerance_m=c.arms.ik_tolerance_m,
                                axis_tolerance_rad=c.arms.ik_orientation_tolerance_rad)
            for name, (base, yaw) in bases.items()
        }
        self.rig = make_rig(c.rig, self.kinematics, path_step_m=c.arms.path_step_m)
        self._mounts = mounts
        self._arm_bases: tuple[ArmBase, ...] | None = None
        self.scene = ClothScene(table_size_m=(c.table_width_m, c.table_depth_m), arm_bases=bases,
                                cameras={OBSERVATION: self.camera, VIEW: self.view_camera},
                                lean_cameras=(OBSERVATION,), rig=self.rig.kind)
        self._reach_maps: dict[str, np.ndarray] | None = None
        self._models: dict[tuple, Any] = {}
        self._targets: dict[tuple, GarmentTarget] = {}
        self._graphs: dict[tuple, MeshGraph] = {}
        # set by reset(); Any because they are None until then (_require_task guards)
        self._task: Any = None
        self._mesh: Any = None
        self._solver: Any = None
        self._cloth_state: Any = None
        self._control: Any = None
        self._graph: Any = None
        self._target: GarmentTarget | None = None

    # -- task ----------------------------------------------------------------------------------
    def reset(self, task: TaskSpec) -> Observation:
        """Load the task's garment in its crumpled initial state (cached or simulated)."""
        from garmentfw.garments import build_mesh, target
        from garmentfw_sapien_cloth.solver import (
            ClothControl,
            ClothSolver,
            SolverConfig,
            model_from_mesh,
        )

        mesh = build_mesh(task.garment)
        g = task.garment
        shape = (str(g.category), g.shape_id, tuple(sorted(g.params.items())), g.resolution_m)
        model_key = (shape, float(task.mass_kg), float(task.stiffness))
        if model_key not in self._models:
            solver_config = SolverConfig(thickness_m=mesh.layer_gap_m)
            if self.config.solver_dt_s is not None:
                solver_config = dataclasses.replace(solver_config, dt_s=self.config.solver_dt_s)
            self._models[model_key] = model_from_mesh(
                mesh, mass_kg=task.mass_kg, stiffness=task.stiffness, config=solver_config,
                label=task.task_id)
        solver = ClothSolver(dataclasses.replace(self._models[model_key], label=task.task_id))
        if shape not in self._targets:
            self._targets[shape] = target(mesh, self.camera)
            self._graphs[shape] = MeshGraph.from_triangles(mesh.triangles, mesh.particle_count)
        for cache in (self._models, self._targets, self._graphs):  # a few recent, oldest out
            while len(cache) > 8:
                cache.pop(next(iter(cache)))
        if task.initial_positions is not None:
            positions = np.asarray(task.initial_positions, dtype=np.float64)
        elif self.config.crumple:
            from garmentfw_sapien_cloth.solver import crumple_state

            crumpler = ClothSolver(solver.model)  # its own work buffers, the same static model
            with span("crumple"):
                positions = crumple_state(task, solver=crumpler).positions
        else:
            positions = mesh.rest_positions
        self._task, self._mesh, self._solver = task, mesh, solver
        self._graph = self._graphs[shape]
        self._cloth_state = solver.state(positions)
        self._control = ClothControl()
        self._target = self._targets[shape]
        rng = np.random.default_rng(task.seed)
        look = self.config.cloth_look
        self.scene.set_cloth_mesh(mesh.triangles,
                                  sample_cloth_rgb(rng, look.hue, look.saturation, look.value))
        self.rig.park()
        return self.observe()

    def _require_task(self) -> None:
        if self._cloth_state is None:
            raise GarmentfwError("the simulator has no garment yet; call reset(task) first")

    # -- observation ---------------------------------------------------------------------------
    def observe(self) -> Observation:
        """Render the top-down RGB-D observation of the current state."""
        self._require_task()
        with span("render"):
            self.scene.set_cloth_vertices(self._cloth_state.positions)
            picture = self.scene.take(OBSERVATION, with_arms=False)
        return Observation(
            rgb=picture.rgb, depth=picture.depth, mask=picture.cloth_mask, camera=self.camera,
            state=self.state(), joint_positions=self.joint_positions(),
            link_poses=self.link_poses(), sim_time_s=float(self._cloth_state.time_s),
            target=self._target, reach_maps=self.reach_maps(), arms=self.arm_bases(),
        )

    def arm_bases(self) -> tuple[ArmBase, ...]:
        """The arms' bases (from ``arms.base_x_m``, ``base_z_m``) and reach (computed once).

        An arm's ``reach_m`` is the largest horizontal distance from its base that its picker
        reaches at every height of ``reach_map_heights_m`` (inverse kinematics), less
        ``reach_margin_m``; its ``robot`` is the rig (``ur5`` or ``pickers``).
        """
        if self._arm_bases is None:
            heights = self.config.reach_map_heights_m
            self._arm_bases = tuple(
                dataclasses.replace(arm, reach_m=min(self.reach_interval(arm.name, h)[1]
                                                     for h in heights) - self.config.reach_margin_m,
                                    robot=str(self.rig.kind))
                for arm in self._mounts
            )
        return self._arm_bases

    def reach_maps(self) -> dict[str, np.ndarray]:
        """Arm name -> reachability map at every configured height (computed once, then cached)."""
        if self._reach_maps is None:
            heights = self.config.reach_map_heights_m
            self._reach_maps = {
                arm: np.logical_and.reduce([self.reachability_map(arm, height_m=h) for h in heights])
                for arm in self.arms
            }
        return self._reach_maps

    def link_poses(self) -> dict[str, np.ndarray]:
        """``<arm>/<link>`` -> 4x4 world pose of every link frame of the rig, metres."""
        return self.rig.link_poses()

    def render_view(self) -> np.ndarray:
        """(H, W, 3) uint8 picture from the view camera, arms or pickers included (for figures)."""
        self._require_task()
        self.scene.set_robot(self.rig.joint_positions(), self.rig.tips())
        self.scene.set_cloth_vertices(self._cloth_state.positions)
        return self.scene.take(VIEW, with_arms=True).rgb

    def state(self) -> PrivilegedState:
        """Particle positions and velocities, and keypoint positions (metres, m/s)."""
        self._require_task()
        positions = self._cloth_state.positions.astype(np.float32)
        keypoints = self._mesh.keypoint_positions(self._cloth_state.positions)
        return PrivilegedState(particle_positions=positions, keypoints=keypoints,
                               particle_velocities=self._cloth_state.velocities.astype(np.float32),
                               triangles=self._mesh.triangles)

    def joint_positions(self) -> dict[str, np.ndarray]:
        """Arm name -> six joint angles, radians (empty with free pickers)."""
        return self.rig.joint_positions()

    def gripper_positions(self) -> dict[str, np.ndarray]:
        """Arm name -> picker tip position, metres."""
        return self.rig.tips()

    # -- reachability --------------------------------------------------------------------------
    def reach_interval(self, arm: str, height_m: float = 0.0) -> tuple[float, float]:
        """(min, max) horizontal distance from ``arm``'s base it reaches at ``height_m``, metres.

        The UR5's (IK), also with free pickers: it sets the masks, not where a picker may go.
        """
        return self.rig.reach_interval(arm, height_m)

    def reachability_map(self, arm: str, *, height_m: float = 0.0) -> np.ndarray:
        """(H, W) bool map of the observation pixels whose table point ``arm`` can reach.

        A pixel is reachable when the picker can be at its table point raised to ``height_m``
        with the tool pointing down (IK within joint limits), ``reach_margin_m`` inside the
        boundary.
        """
        rows, cols = np.mgrid[0: self.camera.height, 0: self.camera.width]
        world = pixel_to_world(self.camera, np.stack([rows, cols], -1).astype(float))
        base = self.kinematics[arm].base.translation
        distance = np.linalg.norm(world[..., :2] - base[:2], axis=-1)
        r_min, r_max = self.reach_interval(arm, height_m)
        margin = self.config.reach_margin_m
        return (distance >= r_min + margin) & (distance <= r_max - margin)

    def reachable(self, paths: Mapping[str, np.ndarray]) -> dict[str, bool]:
        """Whether each arm can follow its polyline path (K, 3) metres (always, with free pickers)."""
        return {arm: self.rig.plan(arm, np.asarray(points, float)).reached
                for arm, points in paths.items()}

    def _check(self, arm: str, path: Path, what: str) -> None:
        if not path.reached:
            raise UnreachableError(
                f"the {arm} arm cannot {what} within its joint limits; choose points within "
                "reach (Observation.reach_maps, reachability_map)")

    # -- grippers ------------------------------------------------------------------------------
    def grasp(self, points_world: Mapping[str, np.ndarray]) -> Mapping[str, int]:
        """Lower each picker at the point's (x, y) onto the cloth and pinch what it touches.

        The picker meets the top-most cloth under the point (:func:`~.gripper.contact_particle`)
        and closes on that particle and its mesh neighbours within ``pad_radius_m``
        (:func:`~.gripper.pinch`): one layer, two at a seam.
        """
        self._require_task()
        positions = self._cloth_state.positions
        picks = {}
        for arm, point in points_world.items():
            p = np.asarray(point, dtype=np.float64).reshape(3).copy()
            contact = contact_particle(positions, self._mesh.triangles, p[:2],
                                       search_radius_m=self.config.grasp_radius_m)
            held = np.zeros(0, np.int32)
            if contact is not None:
                p[2] = float(positions[contact, 2])
                held = pinch(positions, self._graph, contact, pad_radius_m=self.config.pad_radius_m,
                             stack_depth_m=self.config.grasp_stack_depth_m)
            picks[arm] = (p, held)
        return self._hold(picks)

    def grasp_keypoints(self, keypoints: Mapping[str, str]) -> Mapping[str, int]:
        """Privileged grasp: each named arm holds the whole particle group of a keypoint.

        The picker is put at the group's mean position, wherever the keypoint lies in the
        pile; a real gripper can only take the top-most cloth (:meth:`grasp`). For experts
        that read the simulator's state.

        Raises:
            GarmentfwError: A keypoint this garment does not have.

        """
        self._require_task()
        positions = self._cloth_state.positions
        unknown = sorted(set(keypoints.values()) - set(self._mesh.keypoints))
        if unknown:
            raise GarmentfwError(f"keypoints {unknown} not on this garment; it has "
                                 f"{sorted(self._mesh.keypoints)}")
        picks = {}
        for arm, name in keypoints.items():
            group = np.asarray(self._mesh.keypoints[name], dtype=np.int32)
            picks[arm] = (positions[group].mean(axis=0), group)
        return self._hold(picks)

    def _hold(self, picks: Mapping[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, int]:
        """Move each arm's picker to its point (IK) and hold the given particles there."""
        counts: dict[str, int] = {}
        for arm, (point, held) in picks.items():
            path = self.rig.plan(arm, point[None])
            self._check(arm, path, f"reach the grasp point {np.round(point, 3).tolist()}")
            self.rig.put(arm, point, path.joints[-1])
            grasp = self._control.hold(arm, self._cloth_state, held, point)
            counts[arm] = len(grasp.indices)
        return counts

    def gripper_forces_n(self, arms: tuple[str, ...]) -> dict[str, np.ndarray]:
        """Arm name -> (3,) force the cloth exerts on its picker, newtons (zero when empty).

        What a wrist force sensor reads: the cloth's pull on the held particles (their
        constraints and contacts with the rest of the cloth) and their weight, averaged over
        the last simulated chunk (one frame interval while moving).
        """
        self._require_task()
        forces = self._solver.picker_forces()
        return {arm: forces.get(arm, np.zeros(3)) for arm in arms}

    def move(self, targets_world: Mapping[str, np.ndarray], *, speed_m_s: float,
             on_frame: FrameCallback | None = None) -> None:
        """Move the named pickers in straight lines to their targets at ``speed_m_s``.

        All named pickers start and arrive together (the slowest sets the duration); their
        grasped particles follow and the cloth is simulated throughout.
        """
        self._require_task()
        if not 0.0 < speed_m_s <= self.config.max_speed_m_s:
            raise GarmentfwError(f"speed {speed_m_s} m/s outside (0, {self.config.max_speed_m_s}]"
                                 " m/s; give the primitive a speed in that range")
        tips = self.rig.tips()
        starts = {arm: tips[arm] for arm in targets_world}
        ends = {arm: np.asarray(t, dtype=np.float64).reshape(3) for arm, t in targets_world.items()}
        plans = {}
        for arm in targets_world:
            path = self.rig.plan(arm, np.stack([starts[arm], ends[arm]]))
            self._check(arm, path, f"follow the path {np.round(starts[arm], 3).tolist()} -> "
                        f"{np.round(ends[arm], 3).tolist()}")
            plans[arm] = path.joints
        from garmentfw_sapien_cloth.solver import straight_path

        distance = max(float(np.linalg.norm(ends[a] - starts[a])) for a in targets_world)
        dt = self._solver.model.config.dt_s
        steps = max(1, math.ceil(distance / speed_m_s / dt))
        frame_every = max(1, round(self.config.frame_interval_s / dt))
        paths = {arm: straight_path(starts[arm], ends[arm], steps) for arm in targets_world}
        held = [arm for arm in targets_world if arm in self._control.grasps]
        for k0 in range(0, steps, frame_every):  # one solver call per frame interval
            k1 = min(k0 + frame_every, steps)
            if held:
                self._solver.follow(self._cloth_state, self._control,
                                    {arm: paths[arm][k0:k1] for arm in held})
            else:  # the pickers move empty: the cloth only settles meanwhile
                self._solver.simulate(self._cloth_state, self._control, (k1 - k0) * dt)
            for arm, q in plans.items():
                self.rig.put(arm, paths[arm][k1 - 1].copy(),
                             q[min(len(q) - 1, round(k1 / steps * (len(q) - 1)))])
            if on_frame is not None:
                on_frame(self._frame())

    def release(self, arms: tuple[str, ...] | None = None) -> None:
        """Open the pickers of ``arms`` (all when None)."""
        self._require_task()
        for arm in self.arms if arms is None else arms:
            self._control.release(arm)

    def settle(self, *, max_time_s: float, on_frame: FrameCallback | None = None) -> None:
        """Simulate until the fastest particle is slower than ``settle_speed_m_s``.

        The solver's :meth:`~garmentfw_sapien_cloth.solver.ClothSolver.settle`, run in calls of
        at most one frame interval (a frame goes to ``on_frame`` at the end of each interval);
        the grippers keep holding what they hold.
        """
        self._require_task()
        self._solver.settle(
            self._cloth_state, self._control, speed_m_s=self.config.settle_speed_m_s,
            max_time_s=max_time_s, frame_interval_s=self.config.frame_interval_s,
            on_frame=None if on_frame is None else lambda: on_frame(self._frame()))
        if not np.isfinite(self._cloth_state.positions).all():
            raise SimulationError(f"cloth of task {self._task.task_id} has NaN after settling")

    def _frame(self) -> Frame:
        return Frame(sim_time_s=float(self._cloth_state.time_s),
                     particle_positions=self._cloth_state.positions.astype(np.float32),
                     gripper_positions=self.gripper_positions(),
                     joint_positions=self.joint_positions(), link_poses=self.link_poses())

    def close(self) -> None:
        """Release the renderer."""
        self.scene.close()
