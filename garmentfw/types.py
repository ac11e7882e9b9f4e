"""Frozen records that flow between garmentfw components.

Units are SI throughout: metres, seconds, kilograms, radians. Arrays are NumPy arrays; images use
the (row, col) convention of the top-down observation camera. World frame: z up, table top at
z = 0, table centre at the origin; each simulator says where its arm bases stand
(:attr:`Observation.arms`).

Records holding arrays compare by identity (``eq=False``): compare their fields with NumPy.
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

__all__ = [
    "ArmBase",
    "ByValue",
    "CameraModel",
    "Crumple",
    "CrumpleDrag",
    "CrumpleDrop",
    "Difficulty",
    "Direction",
    "EpisodeMeta",
    "Frame",
    "GarmentCategory",
    "GarmentSpec",
    "GarmentTarget",
    "Observation",
    "PrimitiveAction",
    "FlingAssignments",
    "PrimitiveKind",
    "PrimitiveResult",
    "PrivilegedState",
    "SpatialChoice",
    "Split",
    "StepRecord",
    "TaskSpec",
    "crumple_from_mapping",
    "crumple_to_mapping",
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


class ByValue(enum.EnumType):
    """Finds a member by its value under ``[]`` too.

    OmegaConf converts a recipe's string to an Enum-typed config field by member name
    (``Split["test"]``), while recipes write the value (``task.split=test``).
    """

    def __getitem__(cls, name: str) -> Any:
        try:
            return super().__getitem__(name)
        except KeyError:
            return cls(name)  # an unknown value raises ValueError, OmegaConf lists the names


class FlingAssignments(enum.StrEnum, metaclass=ByValue):
    """Which arm may take which grasp of a fling (the fling workspace mask)."""

    BOTH = "both"
    """Either arm may take either grasp (the paper's mask: the union of both assignments)."""
    ORDERED = "ordered"
    """The first arm of :func:`garmentfw.spatial.fling_arms` takes the ``-w`` grasp only."""


class Split(enum.StrEnum, metaclass=ByValue):
    """Which region of a template's parameter space a garment shape comes from."""

    TRAIN = "train"
    """Training shapes."""
    TEST = "test"
    """Held-out shapes, from a disjoint part of the split parameter's range."""


class Difficulty(enum.StrEnum, metaclass=ByValue):
    """How far a task's initial state is from the flat garment."""

    HARD = "hard"
    """Dropped from a height and crumpled (:class:`CrumpleDrop`)."""
    EASY = "easy"
    """The flat garment perturbed by one small pick-and-drag (:class:`CrumpleDrag`)."""


@dataclass(frozen=True)
class GarmentSpec:
    """Which garment: a category and the template parameters that build its mesh."""

    category: GarmentCategory | str
    """Garment category: a built-in :class:`GarmentCategory`, or the name of a garment template
    a plugin registered (``garmentfw_register_garments``)."""
    shape_id: str
    """Stable identifier of the shape, e.g. ``long_sleeve/train/00017``."""
    params: Mapping[str, float] = field(default_factory=dict)
    """Template parameters (lengths in metres), as documented by the garment template."""
    split: Split = Split.TRAIN
    """Shape region (test shapes come from a disjoint part of the parameter space)."""
    resolution_m: float = 0.02
    """Target edge length of the particle mesh, metres."""


@dataclass(frozen=True, kw_only=True)
class CrumpleDrop:
    """A hard task's initial state: the garment dropped by one particle and crumpled.

    The flat garment is rotated about z, the particles around ``lift_particle`` are lifted until
    they are ``drop_height_m`` above the table, the garment hangs, is released and settles; the
    settled garment is centred on the table and translated.
    """

    lift_particle: int
    """Index of the particle lifted (taken modulo the particle count)."""
    drop_height_m: float
    """Height above the table the lifted particle reaches before the release, metres."""
    rotation_rad: float = 0.0
    """Rotation of the flat garment about z before the lift, radians."""
    translate_x_m: float = 0.0
    """x translation of the settled, centred garment, metres."""
    translate_y_m: float = 0.0
    """y translation of the settled, centred garment, metres."""


@dataclass(frozen=True, kw_only=True)
class CrumpleDrag:
    """An easy task's initial state: the flat garment perturbed by one small pick-and-drag.

    The flat garment is rotated about z, the particles around ``lift_particle`` are lifted by
    ``lift_m``, dragged by (``drag_x_m``, ``drag_y_m``), lowered and released; the settled
    garment is centred on the table and translated.
    """

    lift_particle: int
    """Index of the particle picked (taken modulo the particle count)."""
    lift_m: float
    """Height the picked particle is lifted by before the drag, metres."""
    drag_x_m: float = 0.0
    """x length of the drag, metres."""
    drag_y_m: float = 0.0
    """y length of the drag, metres."""
    rotation_rad: float = 0.0
    """Rotation of the flat garment about z before the pick, radians."""
    translate_x_m: float = 0.0
    """x translation of the settled, centred garment, metres."""
    translate_y_m: float = 0.0
    """y translation of the settled, centred garment, metres."""


type Crumple = CrumpleDrop | CrumpleDrag
"""How a task's initial state is made from the flat garment: one record per kind."""

_CRUMPLE_OF: Mapping[Difficulty, type[Crumple]] = MappingProxyType(
    {Difficulty.HARD: CrumpleDrop, Difficulty.EASY: CrumpleDrag})
"""The crumpling kind of each difficulty (how a stored mapping is read back)."""
_STORED_NAMES: Mapping[str, str] = MappingProxyType({"lift_m": "drop_height_m"})
"""Fields stored under another key (the mapping's keys predate the records)."""


def crumple_to_mapping(crumple: Crumple | None) -> dict[str, float]:
    """The stored form of a crumple record: a flat ``key -> float`` mapping (``{}`` for None).

    Recordings and initial-state cache keys hold this form; it is the same as before the
    records existed, so old recordings read and cached states keep their keys.
    """
    if crumple is None:
        return {}
    return {_STORED_NAMES.get(f.name, f.name): float(getattr(crumple, f.name))
            for f in dataclasses.fields(crumple)}


def crumple_from_mapping(difficulty: Difficulty | str,
                         data: Mapping[str, float]) -> Crumple | None:
    """The crumple record of a task of ``difficulty`` from its stored mapping (None if empty).

    Missing keys take the record's defaults (0 for a required one); unknown keys are ignored.

    Raises:
        ValueError: ``difficulty`` is not a :class:`Difficulty`.

    """
    kind = _CRUMPLE_OF[Difficulty(difficulty)]
    if not data:
        return None
    values: dict[str, Any] = {}
    for f in dataclasses.fields(kind):
        key = _STORED_NAMES.get(f.name, f.name)
        if key in data:
            values[f.name] = float(data[key])
        elif f.default is dataclasses.MISSING:
            values[f.name] = 0.0
    values["lift_particle"] = int(values["lift_particle"])
    return kind(**values)


@dataclass(frozen=True)
class TaskSpec:
    """One manipulation task: a garment, its physical parameters and how it is crumpled."""

    task_id: str
    """Stable identifier, e.g. ``long_sleeve/test/0003``."""
    seed: int
    """Seed that generated the task; the same seed gives the same task."""
    garment: GarmentSpec
    """The garment."""
    difficulty: Difficulty = Difficulty.HARD
    """How far the initial state is from the flat garment (the task set the task belongs to)."""
    mass_kg: float = 0.5
    """Total garment mass, kilograms."""
    stiffness: float = 0.9
    """Dimensionless stiffness in [0, 1] mapped by the solver to its constraint compliance."""
    crumple: Crumple | None = None
    """How the initial state is made from the flat garment; None: the task gives no crumpling
    (a simulator starts from the flat garment, or, like the fake one, draws its own)."""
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


@dataclass(frozen=True)
class ArmBase:
    """One robot arm as its simulator mounts it: where its base stands and how far it reaches.

    The simulator owns its robots and reports them in every :attr:`Observation.arms`; spatial
    action masks, arm choice and recordings read them from there.
    """

    name: str
    """Arm name, one of :attr:`garmentfw.core.Simulator.arms` (e.g. ``left``)."""
    position_m: tuple[float, float, float]
    """Origin of the arm's base in the world frame, metres."""
    yaw_rad: float
    """Rotation of the base about world z, radians (0: the base's x axis along world +x)."""
    reach_m: float
    """Largest horizontal distance from the base at which the picker reaches the table, metres
    (>= 0): the radius of the reach disc that spatial action masks use where the observation
    has no reach map for this arm."""
    robot: str = ""
    """What moves this arm's picker, as its simulator names it (e.g. ``ur5``, or ``pickers`` for
    a free picker); recorded with every observation, so an episode says which rig made it.
    Empty when not known."""

    def __post_init__(self) -> None:
        position = np.asarray(self.position_m, dtype=np.float64)
        if position.shape != (3,) or not np.isfinite(position).all():
            raise ValueError(f"arm {self.name!r}: position_m must be 3 finite metres, got {self.position_m}")
        if not (np.isfinite(self.yaw_rad) and np.isfinite(self.reach_m) and self.reach_m >= 0):
            raise ValueError(f"arm {self.name!r}: yaw_rad must be finite and reach_m >= 0 m, got "
                             f"{self.yaw_rad}, {self.reach_m}")
        object.__setattr__(self, "position_m", tuple(float(v) for v in position))
        object.__setattr__(self, "yaw_rad", float(self.yaw_rad))
        object.__setattr__(self, "reach_m", float(self.reach_m))

    @classmethod
    def facing_pair(cls, base_x_m: float, *, reach_m: float, base_z_m: float = 0.0
                    ) -> tuple[ArmBase, ArmBase]:
        """Two arms facing each other across the table centre along x.

        ``left`` stands at ``(-base_x_m, 0, base_z_m)`` facing +x (yaw 0), ``right`` at
        ``(+base_x_m, 0, base_z_m)`` facing -x (yaw pi); both reach ``reach_m`` metres.
        """
        return (cls("left", (-base_x_m, 0.0, base_z_m), 0.0, reach_m),
                cls("right", (base_x_m, 0.0, base_z_m), float(np.pi), reach_m))

    def world_from_base(self) -> np.ndarray:
        """4x4 rigid transform taking base-frame points (metres) to the world frame."""
        c, s = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        pose = np.eye(4)
        pose[:2, :2] = [[c, -s], [s, c]]
        pose[:3, 3] = self.position_m
        return pose

    def distance_xy_m(self, point_world: np.ndarray) -> float:
        """Horizontal distance from the base to a world point, metres."""
        offset = np.asarray(point_world, dtype=np.float64).ravel()[:2] - self.position_m[:2]
        return float(np.hypot(offset[0], offset[1]))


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
    when the simulator does not know; spatial action masks then use the arm's reach disc)."""
    arms: tuple[ArmBase, ...] = ()
    """The simulator's arms in :attr:`garmentfw.core.Simulator.arms` order: base poses and
    reach (set by every simulator; empty when unknown)."""


@dataclass(frozen=True, eq=False)
class SpatialChoice:
    """How a spatial-action-map policy (APS-Net, FlingBot, Cloth Funnels) chose an action.

    Such a policy scores every pixel of every image of its transform set
    (:class:`garmentfw.spatial.TransformSet`) and takes the argmax; this record says which
    transformed image held the chosen pixel and what the policy expected of it. It is
    provenance for recordings and figures: the primitive reads only the action's points.
    """

    transform_index: int
    """Index of the transformed image that held the action in the policy's transform set."""
    rotation_rad: float
    """That image's rotation ``theta_k``: the world angle (from +x towards +y, seen from above)
    of its column axis, along which a fling's grasp axis and a pick-and-place's move run,
    radians."""
    scale: float
    """That image's magnification ``s_k`` (dimensionless; above 1 zooms in)."""
    value: float | None = None
    """The policy's predicted value of the action (the masked map's maximum); None when the
    policy drew the action without scoring it (e.g. the random policy)."""
    value_map: np.ndarray | None = None
    """(H, W) float32 masked value map of the chosen primitive in the chosen transform,
    resampled into the observation frame (``-inf`` where masked or outside the transformed
    image): the map the argmax was taken from. None when not kept."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "transform_index", int(self.transform_index))
        object.__setattr__(self, "rotation_rad", float(self.rotation_rad))
        object.__setattr__(self, "scale", float(self.scale))
        if self.value is not None:
            object.__setattr__(self, "value", float(self.value))
        if self.value_map is not None:
            value_map = np.asarray(self.value_map, dtype=np.float32)
            if value_map.ndim != 2:
                raise ValueError(f"value_map must be (H, W), got {value_map.shape}")
            object.__setattr__(self, "value_map", value_map)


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
    choice: SpatialChoice | None = None
    """How a spatial-action-map policy chose this action (transform, value, value map); None
    for a policy that does not choose on transformed images. Primitives ignore it."""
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
