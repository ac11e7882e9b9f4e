"""The SAPIEN scene: table, rig, lights, cameras and the cloth render mesh.

The rig is two UR5 arms or two picker spheres. SAPIEN draws; it simulates nothing here. The arms are kinematic (their joint angles are set from
IK), the free pickers are spheres put at the picker positions, and the cloth's vertices come from the cloth solver: each observation replaces the cloth's
render shape with one built from the current particle positions (SAPIEN 3 has no CPU API to
update a mesh's vertices in place).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import sapien

from garmentfw.types import CameraModel
from garmentfw_sapien_cloth.config import RigKind
from garmentfw_sapien_cloth.render import depth_from_position, sapien_camera_pose, vertex_normals
from garmentfw_sapien_cloth.robot.kinematics import ur5_package_dir, ur5_urdf_path
from garmentfw_sapien_cloth.shaders import lean_shader_dir

__all__ = ["ClothScene", "Picture"]

_TABLE_RGBA = (0.55, 0.52, 0.48, 1.0)
_TABLE_THICKNESS_M = 0.04
_FLOOR_Z_M = -0.75
_PICKER_RADIUS_M = 0.02
_PICKER_RGBA = (0.15, 0.35, 0.85, 1.0)


@functools.cache
def _renderer() -> sapien.render.SapienRenderer:
    """The process's one renderer, kept alive on purpose.

    SAPIEN drops its device (and compiled shaders, ~10 s to rebuild on lavapipe) when the last
    scene goes; this reference keeps it.
    """
    return sapien.render.SapienRenderer()


@dataclass(frozen=True, eq=False)
class Picture:
    """What a camera took: colour, depth and the cloth's segmentation mask."""

    rgb: np.ndarray
    """(H, W, 3) uint8 colour."""
    depth: np.ndarray
    """(H, W) float32 distance along the optical axis, metres."""
    cloth_mask: np.ndarray
    """(H, W) bool: pixels whose nearest surface is the cloth."""
    arm_mask: np.ndarray
    """(H, W) bool: pixels whose nearest surface belongs to an arm."""


class ClothScene:
    """Builds and draws the table scene with its rig.

    Args:
        table_size_m: (x, y) size of the table top, metres; its top is at z = 0.
        arm_bases: Arm name -> (base position (3,) metres, yaw about z in radians).
        rig: ``ur5``, a UR5 at each base; ``pickers``, a sphere per arm at its picker.
        cameras: Camera name -> camera model (OpenCV frame, see :mod:`garmentfw.camera`).
        lean_cameras: Cameras drawn with the lean shader pack (:mod:`.shaders`: the same mask
            and depth, faster); the others use SAPIEN's default pack.

    """

    def __init__(
        self,
        *,
        table_size_m: tuple[float, float],
        arm_bases: Mapping[str, tuple[np.ndarray, float]],
        cameras: Mapping[str, CameraModel],
        lean_cameras: tuple[str, ...] = (),
        rig: RigKind = RigKind.UR5,
    ) -> None:
        _renderer()
        self.scene = sapien.Scene()
        self.scene.set_ambient_light([0.35, 0.35, 0.35])
        self.scene.add_directional_light([0.3, 0.4, -1.0], [0.9, 0.9, 0.9], shadow=False)
        self.scene.add_point_light([0.0, 0.0, 2.5], [0.6, 0.6, 0.6])
        self._add_box("table", (0.0, 0.0, -_TABLE_THICKNESS_M / 2),
                      (table_size_m[0] / 2, table_size_m[1] / 2, _TABLE_THICKNESS_M / 2), _TABLE_RGBA)
        self._add_box("floor", (0.0, 0.0, _FLOOR_Z_M - 0.01), (4.0, 4.0, 0.01), (0.3, 0.3, 0.32, 1.0))
        self.arms: dict[str, sapien.physx.PhysxArticulation] = {}
        self.pickers: dict[str, sapien.Entity] = {}
        entities: list[sapien.Entity] = []
        if RigKind(rig) is RigKind.UR5:
            loader = self.scene.create_urdf_loader()
            loader.fix_root_link = True
            for name, (position, yaw) in arm_bases.items():
                arm = loader.load(str(ur5_urdf_path()), package_dir=str(ur5_package_dir()))
                arm.set_root_pose(sapien.Pose(np.asarray(position, np.float32),
                                              _quat_z(float(yaw))))
                arm.set_name(name)
                self.arms[name] = arm
            entities = [link.entity for arm in self.arms.values() for link in arm.links]
        else:
            for name in arm_bases:
                builder = self.scene.create_actor_builder()
                builder.add_sphere_visual(radius=_PICKER_RADIUS_M, material=sapien.render.RenderMaterial(
                    base_color=list(_PICKER_RGBA), roughness=0.5))
                self.pickers[name] = builder.build_kinematic(name=f"{name}_picker")
            entities = list(self.pickers.values())
        self._arm_ids = np.array(sorted(entity.per_scene_id for entity in entities))
        self._arm_bodies = [
            body for entity in entities
            if (body := entity.find_component_by_type(sapien.render.RenderBodyComponent))
        ]
        self._arms_shown = True
        self.cameras = dict(cameras)
        self._sapien_cameras: dict[str, sapien.render.RenderCameraComponent] = {}
        for name, model in cameras.items():
            self._sapien_cameras[name] = self._add_camera(name, model, lean=name in lean_cameras)
        self._cloth = sapien.Entity()
        self._cloth.set_name("cloth")
        self._cloth_body: sapien.render.RenderBodyComponent | None = None
        self._cloth_material = sapien.render.RenderMaterial(base_color=[0.8, 0.2, 0.2, 1.0],
                                                            roughness=0.9, specular=0.1)
        self._triangles: np.ndarray | None = None
        self.scene.add_entity(self._cloth)
        self.cloth_id = self._cloth.per_scene_id

    def _add_box(self, name: str, centre: tuple[float, float, float],
                 half: tuple[float, float, float], rgba: tuple[float, ...]) -> None:
        builder = self.scene.create_actor_builder()
        builder.add_box_visual(half_size=half, material=sapien.render.RenderMaterial(
            base_color=list(rgba), roughness=0.9))
        actor = builder.build_static(name=name)
        actor.set_pose(sapien.Pose(centre))

    def _add_camera(self, name: str, model: CameraModel, *,
                    lean: bool) -> sapien.render.RenderCameraComponent:
        fy = float(model.intrinsics[1, 1])
        fovy = 2.0 * float(np.arctan(0.5 * model.height / fy))
        sapien.render.set_camera_shader_dir(lean_shader_dir() if lean else "default")
        try:
            camera = self.scene.add_camera(name, model.width, model.height, fovy, 0.05, 10.0)
        finally:
            sapien.render.set_camera_shader_dir("default")
        camera.set_focal_lengths(float(model.intrinsics[0, 0]), fy)
        # SAPIEN's principal point counts from the pixel corner; ours from the centre of pixel 0
        camera.set_principal_point(float(model.intrinsics[0, 2]) + 0.5,
                                   float(model.intrinsics[1, 2]) + 0.5)
        pose = sapien_camera_pose(model)
        camera.entity.set_pose(sapien.Pose(pose))
        return camera

    def set_cloth_mesh(self, triangles: np.ndarray, rgb: np.ndarray) -> None:
        """Set the cloth's topology and colour (its vertices come with :meth:`set_cloth_vertices`).

        Triangles are drawn from both sides (each is added twice, once per winding).
        """
        t = np.asarray(triangles, dtype=np.uint32)
        self._triangles = np.concatenate([t, t[:, ::-1]])
        self._cloth_material = sapien.render.RenderMaterial(
            base_color=[*map(float, rgb), 1.0], roughness=0.9, specular=0.1)
        if self._cloth_body is not None:
            self._cloth.remove_component(self._cloth_body)
            self._cloth_body = None

    def set_cloth_vertices(self, vertices: np.ndarray) -> None:
        """Replace the cloth's render shape with one at ``vertices`` (N, 3) metres."""
        if self._triangles is None:
            raise RuntimeError("set_cloth_mesh must be called before set_cloth_vertices")
        v = np.asarray(vertices, dtype=np.float32)
        half = len(self._triangles) // 2
        normals = vertex_normals(v, self._triangles[:half])
        # one copy of the vertices per side, so each side has normals facing its viewer
        verts = np.concatenate([v, v])
        norms = np.concatenate([normals, -normals])
        tris = np.concatenate([self._triangles[:half], self._triangles[half:] + len(v)])
        shape = sapien.render.RenderShapeTriangleMesh(
            verts, tris.astype(np.uint32), norms, np.zeros((len(verts), 2), np.float32),
            self._cloth_material)
        body = sapien.render.RenderBodyComponent()
        body.attach(shape)
        if self._cloth_body is not None:
            self._cloth.remove_component(self._cloth_body)
        self._cloth.add_component(body)
        self._cloth_body = body

    def set_joint_positions(self, joints: Mapping[str, np.ndarray]) -> None:
        """Set each named arm's six joint angles, radians."""
        for name, q in joints.items():
            self.arms[name].set_qpos(np.asarray(q, dtype=np.float32))

    def set_robot(self, joints: Mapping[str, np.ndarray], tips: Mapping[str, np.ndarray]) -> None:
        """Pose the rig: the UR5s' joint angles (radians), or the pickers at ``tips`` (metres)."""
        if self.arms:
            self.set_joint_positions(joints)
        for name, tip in tips.items():
            if name in self.pickers:
                self.pickers[name].set_pose(sapien.Pose(np.asarray(tip, np.float32)))

    def show_arms(self, shown: bool) -> None:
        """Draw the arms or leave them out of the next pictures."""
        if shown == self._arms_shown:
            return
        for body in self._arm_bodies:
            body.visibility = 1.0 if shown else 0.0
        self._arms_shown = shown

    def take(self, camera: str, *, with_arms: bool = True) -> Picture:
        """Render the named camera, with or without the rig (arms or pickers)."""
        self.show_arms(with_arms)
        self.scene.update_render()
        cam = self._sapien_cameras[camera]
        cam.take_picture()
        rgba = cam.get_picture("Color")
        position = cam.get_picture("Position")
        segmentation = cam.get_picture("Segmentation")
        rgb = np.clip(rgba[..., :3] * 255.0 + 0.5, 0, 255).astype(np.uint8)
        actor_id = segmentation[..., 1]
        return Picture(
            rgb=rgb,
            depth=depth_from_position(position),
            cloth_mask=actor_id == self.cloth_id,
            arm_mask=np.isin(actor_id, self._arm_ids),
        )

    def close(self) -> None:
        """Drop the SAPIEN scene."""
        self.scene.clear()
        self._sapien_cameras.clear()


def _quat_z(yaw: float) -> np.ndarray:
    return np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)], dtype=np.float32)
