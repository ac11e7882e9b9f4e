"""Frozen records that flow between garmentfw components.

Units are SI throughout: metres, seconds, kilograms, radians. Arrays are NumPy arrays; images use
the (row, col) convention of the top-down observation camera. World frame: z up, table top at
z = 0, table centre at the origin, arm bases at x = +-0.765 m.

Records holding arrays compare by identity (``eq=False``): compare their fields with NumPy.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

__all__ = [
    "CameraModel",
    "Direction",
    "EpisodeMeta",
    "Frame",
    "GarmentCategory",
    "GarmentSpec",
    "GarmentTarget",
    "Observation",
    "PrimitiveAction",
    "PrimitiveKind",
    "PrimitiveResult",
    "PrivilegedState",
    "StepRecord",
    "TaskSpec",
]

_EMPTY: Mapping[str, Any] = MappingProxyType({})


class Direction(enum.StrEnum):
    """Which way a metric improves."""

    HIGHER = "higher"
    LOWER = "lower"

    def best(self, values: list[float]) -> float:
        """The best of ``values``."""
        return max(values) if self is Direction.HIGHER else min(values)

    def reached(self, value: float, threshold: float) -> bool:
        """``value`` is at least as good as ``threshold``."""
        return value >= threshold if self is Direction.HIGHER else value <= threshold


class GarmentCategory(enum.StrEnum):
    """Garment categories the framework knows."""

    LONG_SLEEVE = "long_sleeve"
    PANTS = "pants"
    SKIRT = "skirt"
    TSHIRT = "tshirt"
    TOWEL = "towel"


class PrimitiveKind(enum.StrEnum):
    """Closed set of manipulation primitives."""

    FLING = "fling"
    """Two arms grasp two points, lift, stretch, swing forward and back, lay the cloth down."""
    PICK_PLACE = "pick_place"
    """One arm picks a point, lifts, moves and places it."""
    FOLD_STEP = "fold_step"
    """One or two simultaneous pick-and-place moves issued by a folding heuristic."""


@dataclass(frozen=True)
class GarmentSpec:
    """Which garment: a category and the template parameters that build its mesh."""

    category: GarmentCategory
    """Garment category."""
    shape_id: str
    """Stable identifier of the shape, e.g. ``long_sleeve/train/00017``."""
    params: Mapping[str, float] = field(default_factory=dict)
    """Template parameters (lengths in metres), as documented by the garment template."""
    split: str = "train"
    """``train`` or ``test`` (test shapes come from a disjoint part of the parameter space)."""
    resolution_m: float = 0.02
    """Target edge length of the particle mesh, metres."""


@dataclass(frozen=True)
class TaskSpec:
    """One manipulation task: a garment, its physical parameters and how it is crumpled."""

    task_id: str
    """Stable identifier, e.g. ``long_sleeve/test/0003``."""
    seed: int
    """Seed that generated the task; the same seed gives the same task."""
    garment: GarmentSpec
    """The garment."""
    difficulty: str = "hard"
    """``hard`` (crumpled by a drop) or ``easy`` (small perturbation of the flat state)."""
    mass_kg: float = 0.5
    """Total garment mass, kilograms."""
    stiffness: float = 0.9
    """Dimensionless stiffness in [0, 1] mapped by the solver to its constraint compliance."""
    crumple: Mapping[str, float] = field(default_factory=dict)
    """Crumpling parameters: ``rotation_rad``, ``lift_particle``, ``drop_height_m``,
    ``translate_x_m``, ``translate_y_m``."""
    initial_positions: np.ndarray | None = field(default=None, compare=False)
    """Cached settled particle positions (N, 3) float32 in metres, or None to simulate them."""


@dataclass(frozen=True, eq=False)
class CameraModel:
    """A pinhole camera: intrinsics and its pose in the world.

    The camera frame is OpenCV's: x right, y down, z forward (into the scene).
    """

    width: int
    """Image width, pixels."""
    height: int
    """Image height, pixels."""
    intrinsics: np.ndarray
    """3x3 matrix K (fx, fy, cx, cy in pixels)."""
    world_from_camera: np.ndarray
    """4x4 rigid transform taking camera-frame points (metres) to the world frame."""


@dataclass(frozen=True, eq=False)
class PrivilegedState:
    """Simulator ground truth that a real robot would not observe."""

    particle_positions: np.ndarray
    """(N, 3) float32 particle positions in the world frame, metres."""
    keypoints: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Keypoint name -> (3,) world position, metres (mean of the keypoint's particle group)."""
    particle_velocities: np.ndarray | None = None
    """(N, 3) float32 velocities, metres per second, when the simulator provides them."""
    triangles: np.ndarray | None = None
    """(M, 3) int32 particle indices of the cloth's triangles (fixed during an episode)."""


@dataclass(frozen=True, eq=False)
class GarmentTarget:
    """The goal state of a garment: its canonical flat pose as the observation camera sees it."""

    mask: np.ndarray
    """(H, W) bool target mask in the observation image (not rotation/translation invariant)."""
    particle_positions: np.ndarray
    """(N, 3) float32 canonical flat particle positions, metres."""
    keypoints_world: Mapping[str, np.ndarray]
    """Keypoint name -> (3,) target position, metres."""
    keypoints_pixel: Mapping[str, np.ndarray]
    """Keypoint name -> (2,) target pixel (row, col) of the observation image."""
    flat_area_m2: float
    """Area the garment covers when laid flat (both layers overlap), square metres."""


@dataclass(frozen=True, eq=False)
class Observation:
    """What the policy sees after a reset or a primitive."""

    rgb: np.ndarray
    """(H, W, 3) uint8 colour image of the top-down camera."""
    depth: np.ndarray
    """(H, W) float32 distance along the optical axis, metres."""
    mask: np.ndarray
    """(H, W) bool garment mask."""
    camera: CameraModel
    """The camera that took the images."""
    state: PrivilegedState | None = None
    """Privileged simulator state; None on a real robot."""
    joint_positions: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Arm name -> joint angles in radians (UR5: 6 values)."""
    link_poses: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Robot link frame name (e.g. ``left/wrist_3_link``) -> 4x4 world pose, metres."""
    sim_time_s: float = 0.0
    """Simulated time of the observation, seconds since reset."""
    target: GarmentTarget | None = None
    """The garment's goal state as this camera sees it (set by simulators; None if unknown)."""
    reach_maps: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Arm name -> (H, W) bool map of the pixels whose table point that arm can reach (empty
    when the simulator does not know; spatial action masks then use a reach radius)."""


@dataclass(frozen=True, eq=False)
class PrimitiveAction:
    """A primitive and its parameters, in world and in pixel coordinates.

    ``picks_world[i]`` is grasped by ``arms[i]``; for pick-and-place and fold steps
    ``places_world[i]`` is where that grasp is released. A fling has no places: its trajectory is
    the primitive's own (lift, stretch, swing, lay down).
    """

    kind: PrimitiveKind
    """Which primitive."""
    picks_world: np.ndarray
    """(K, 3) grasp points, metres, world frame."""
    places_world: np.ndarray | None = None
    """(K, 3) release points, metres, world frame; None for a fling."""
    picks_pixel: np.ndarray | None = None
    """(K, 2) grasp pixels (row, col) of the observation image, when the policy chose in pixels."""
    places_pixel: np.ndarray | None = None
    """(K, 2) release pixels (row, col), when known."""
    arms: tuple[str, ...] = ()
    """Arm assigned to each grasp (``left``/``right``); empty lets the primitive choose."""
    grasp_keypoints: tuple[str, ...] = ()
    """Privileged: the keypoint whose particle group each grasp holds, for experts that read
    the simulator's state; a simulator that can (``PrivilegedGrasp``) grasps those particles
    wherever they lie instead of the top-most cloth at ``picks_world``. Empty: a real grasp."""
    rotation_rad: float | None = None
    """Rotation of the transformed image that held the chosen action, radians."""
    scale: float | None = None
    """Scale of the transformed image that held the chosen action."""
    transform_index: int | None = None
    """Index into the policy's transform set."""
    value: float | None = None
    """Predicted value of the action."""
    value_map: np.ndarray | None = None
    """(H, W) float32 value map the action was chosen from, in the observation frame."""
    info: Mapping[str, Any] = _EMPTY
    """Anything else a policy wants recorded (JSON-serialisable)."""

    def __post_init__(self) -> None:
        picks = np.asarray(self.picks_world, dtype=np.float64)
        if picks.ndim != 2 or picks.shape[1] != 3:
            raise ValueError(f"picks_world must be (K, 3), got {picks.shape}")
        if self.places_world is not None and np.shape(self.places_world) != picks.shape:
            raise ValueError(
                f"places_world {np.shape(self.places_world)} must match picks {picks.shape}"
            )
        if self.arms and len(self.arms) != len(picks):
            raise ValueError(f"{len(self.arms)} arms for {len(picks)} grasps")
        object.__setattr__(self, "picks_world", picks)


@dataclass(frozen=True, eq=False)
class Frame:
    """One dense sample taken while a primitive runs (for motion playback)."""

    sim_time_s: float
    """Simulated time, seconds since reset."""
    particle_positions: np.ndarray
    """(N, 3) float32 particle positions, metres."""
    gripper_positions: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Arm name -> (3,) gripper (picker) position, metres."""
    joint_positions: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Arm name -> joint angles, radians."""
    link_poses: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Robot link frame name -> 4x4 world pose, metres."""
    rgb: np.ndarray | None = None
    """Optional (H, W, 3) uint8 image rendered at this instant."""


@dataclass(frozen=True, eq=False)
class PrimitiveResult:
    """What executing a primitive produced."""

    observation: Observation
    """Observation after the primitive and settling."""
    frames: tuple[Frame, ...] = ()
    """Dense samples taken during the primitive (empty unless requested)."""
    reachable: bool = True
    """False when the arms could not follow the whole trajectory (flag mode)."""
    info: Mapping[str, Any] = _EMPTY
    """Primitive diagnostics (e.g. grasped particle count, wall time)."""


@dataclass(frozen=True, eq=False)
class StepRecord:
    """One decision of an episode: what was seen, what was done, what it scored."""

    episode_id: str
    """Episode identifier."""
    index: int
    """Step index, from 0."""
    before: Observation
    """Observation the policy acted on."""
    action: PrimitiveAction
    """The chosen action."""
    after: Observation
    """Observation after the primitive."""
    metrics: Mapping[str, float]
    """Metric name -> value of the ``after`` state (e.g. coverage, iou, kd)."""
    reward_terms: Mapping[str, float]
    """Raw reward terms (e.g. r_c, r_i, r_k, their deltas) beside the weighted ``reward``."""
    reward: float
    """Weighted reward of the step."""
    terminated: bool = False
    """The task's success condition holds after the step (Gymnasium's ``terminated``)."""
    truncated: bool = False
    """The step limit ended the episode here without success (Gymnasium's ``truncated``)."""
    reachable: bool = True
    """False when the arms could not follow the whole trajectory of the action."""
    info: Mapping[str, Any] = _EMPTY
    """The primitive's diagnostics (:attr:`PrimitiveResult.info`), JSON-serialisable."""
    frames: tuple[Frame, ...] = ()
    """Dense samples recorded during the primitive."""
    wall_time_s: float = 0.0
    """Wall-clock seconds the step took (policy + primitive)."""

    @property
    def done(self) -> bool:
        """The episode ends with this step (``terminated or truncated``)."""
        return self.terminated or self.truncated


@dataclass(frozen=True)
class EpisodeMeta:
    """What is needed to reproduce an episode."""

    episode_id: str
    """Episode identifier, unique within a run."""
    task: TaskSpec
    """The task."""
    seed: int
    """Episode seed (policy and simulator randomness derive from it)."""
    config: Mapping[str, Any] = field(default_factory=dict)
    """Resolved configuration of the run, as plain containers."""
    versions: Mapping[str, str] = field(default_factory=dict)
    """Distribution name -> version of the core and every loaded plugin."""
    git_revision: str = ""
    """Git revision of the source tree, when it is a checkout."""
