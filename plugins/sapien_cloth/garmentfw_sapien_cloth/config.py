"""Configuration of the SAPIEN cloth simulator (plain dataclasses; imports nothing heavy)."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

from garmentfw.types import ByValue
from garmentfw.validation import at_least, between, non_negative, positive, validate

__all__ = ["ArmsConfig", "CameraConfig", "ClothLookConfig", "RigKind", "SapienClothConfig"]


class RigKind(enum.StrEnum, metaclass=ByValue):
    """Which robots move the pickers (``sim.rig``; :mod:`garmentfw_sapien_cloth.robot.rig`)."""

    UR5 = "ur5"
    """Two kinematic UR5 arms facing each other (IK along every path, joint limits)."""
    PICKERS = "pickers"
    """Two free pickers, as in the paper's simulation (no joints; every path reached; the
    UR5 rig's bases and reach for the action masks)."""


@dataclass
class CameraConfig:
    """A top-down pinhole camera above the table."""

    width: int = field(default=128, metadata=at_least(1, "pixels"))
    """Image width, pixels."""
    height: int = field(default=128, metadata=at_least(1, "pixels"))
    """Image height, pixels."""
    height_m: float = field(default=2.0, metadata=positive("m"))
    """Height of the optical centre above the table top, metres (Cloth Funnels: 2 m)."""
    fovy_rad: float = field(
        default=math.radians(39.6), metadata=between(0, math.pi, "rad", low_open=True, high_open=True)
    )
    """Vertical field of view, radians (Cloth Funnels: 39.6 deg)."""
    offset_xy_m: tuple[float, float] = (0.0, 0.0)
    """Horizontal position of the optical centre, metres."""

    def __post_init__(self) -> None:
        validate(self)


@dataclass
class ArmsConfig:
    """The two UR5 arms facing each other across the table.

    Their bases and reach go out in every ``Observation.arms``: spatial action masks, arm choice
    and recordings read them from there. A gripper path an arm cannot follow raises
    :class:`garmentfw.errors.UnreachableError` (primitives check first, by their
    ``on_unreachable``).
    """

    base_x_m: float = field(default=0.765, metadata=non_negative("m"))
    """Distance of each arm base from the table centre along x, metres (``left`` at -x,
    ``right`` at +x; APS-Net's rig: 0.765 m)."""
    base_z_m: float = 0.0
    """Height of the arm bases, metres (mounted on the table top)."""
    tool_length_m: float = field(default=0.16, metadata=non_negative("m"))
    """Distance from the UR5 flange (``tool0``) to the picker tip along the tool axis, metres
    (about a Robotiq 2F-85 gripper)."""
    ik_tolerance_m: float = field(default=0.005, metadata=positive("m"))
    """Position error below which an IK solution counts as reaching its target, metres."""
    ik_orientation_tolerance_rad: float = field(default=0.1, metadata=positive("rad"))
    """Tool-axis error below which the picker counts as pointing down, radians."""
    path_step_m: float = field(default=0.02, metadata=positive("m"))
    """Spacing of the IK samples along a gripper path when checking reachability, metres."""

    def __post_init__(self) -> None:
        validate(self)


@dataclass
class ClothLookConfig:
    """How the cloth is drawn: its colour is drawn uniformly from HSV ranges at every reset."""

    hue: tuple[float, float] = field(default=(0.0, 1.0), metadata=between(0, 1))
    """Hue range in [0, 1]."""
    saturation: tuple[float, float] = field(default=(0.4, 0.9), metadata=between(0, 1))
    """Saturation range in [0, 1]."""
    value: tuple[float, float] = field(default=(0.5, 0.9), metadata=between(0, 1))
    """Value (brightness) range in [0, 1]."""

    def __post_init__(self) -> None:
        validate(self)


@dataclass
class SapienClothConfig:
    """The SAPIEN cloth simulator (dual UR5 or free pickers, ``rig``)."""

    camera: CameraConfig = field(default_factory=CameraConfig)
    """The observation camera."""
    view_camera: CameraConfig = field(
        default_factory=lambda: CameraConfig(width=640, height=480, fovy_rad=math.radians(45.0))
    )
    """A higher-resolution camera for pictures: its size and field of view (its pose comes from
    ``view_camera_eye_m`` and ``view_camera_target_m``; ``height_m`` and ``offset_xy_m`` are
    not used)."""
    view_camera_eye_m: tuple[float, float, float] = (0.0, -1.9, 1.5)
    """Position of the picture camera, metres; it looks at ``view_camera_target_m``."""
    view_camera_target_m: tuple[float, float, float] = (0.0, 0.0, 0.2)
    """Point the picture camera looks at, metres."""
    rig: RigKind = RigKind.UR5
    """Which robots move the pickers: ``ur5`` or ``pickers`` (:class:`RigKind`)."""
    arms: ArmsConfig = field(default_factory=ArmsConfig)
    """The arms (the UR5s; with ``rig=pickers`` their bases and reach still set the masks)."""
    cloth_look: ClothLookConfig = field(default_factory=ClothLookConfig)
    """Cloth colour ranges."""
    table_width_m: float = field(default=1.53, metadata=positive("m"))
    """Table size along x (between the arms), metres (the paper: 1.53 m)."""
    table_depth_m: float = field(default=1.53, metadata=positive("m"))
    """Table size along y, metres."""
    grasp_radius_m: float = field(default=0.025, metadata=positive("m"))
    """A grasp point off the cloth's outline (no triangle under it) still grasps the highest
    particle within this horizontal distance, metres; farther, the grasp misses."""
    pad_radius_m: float = field(default=0.025, metadata=positive("m"))
    """Reach of the gripper pads from the contact particle, metres: the pinch holds the
    contact's mesh neighbours within it (at 2 cm spacing: the contact and its four edge
    neighbours, also where the cloth is stretched a little; not the diagonal ones)."""
    grasp_stack_depth_m: float = field(default=0.0, metadata=non_negative("m"))
    """A pinch also holds the cloth within ``pad_radius_m`` under the contact down to this
    depth, metres, whichever sheet it belongs to (fingers that close through a stack of folded
    layers, as the paper's pickers take the particles near them); 0: the contact's sheet only."""
    reach_map_heights_m: tuple[float, ...] = field(default=(0.03, 0.13, 0.25), metadata=positive("m"))
    """Picker heights at which the per-arm reachability maps sent with every observation must
    hold, metres: a pixel is reachable when it is at every height (grasp, rise, pick-and-place
    lift), so a masked action can follow its whole vertical path. Each arm's ``reach_m`` in
    ``Observation.arms`` is the largest distance from its base reached at every height."""
    reach_margin_m: float = field(default=0.03, metadata=non_negative("m"))
    """The reachability maps and each arm's ``reach_m`` stop this far inside the reach found by
    inverse kinematics, metres. Paths are solved from the arm's current joints, and within about
    2 cm of that boundary some of them fail where the outward sweep of the map succeeded."""
    frame_interval_s: float = field(default=1.0 / 30.0, metadata=positive("s"))
    """Simulated time between dense frames reported while moving, seconds."""
    settle_speed_m_s: float = field(default=0.05, metadata=positive("m/s"))
    """The cloth is at rest when its fastest particle moves slower than this, metres per second."""
    max_speed_m_s: float = field(default=3.0, metadata=positive("m/s"))
    """Highest gripper speed accepted by ``move``, metres per second."""
    crumple: bool = True
    """Crumple the garment at reset (when the task has no cached initial positions)."""
    solver_dt_s: float | None = field(default=None, metadata=positive("s"))
    """Cloth solver substep, seconds; None keeps the solver's default (1/600 s)."""

    def __post_init__(self) -> None:
        validate(self)
        try:
            self.rig = RigKind[str(self.rig)]
        except ValueError:
            from garmentfw.errors import ConfigError

            raise ConfigError(f"sim.rig = {self.rig!r}; use {' or '.join(r.value for r in RigKind)}") from None
