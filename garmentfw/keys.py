"""Names defined once: MCAP topics, Foxglove schema names, metadata records, LeRobot feature keys.

The recorder (:mod:`garmentfw.record`), the exporter (:mod:`garmentfw.export`) and anything that
reads their output (training, notebooks) import these constants instead of spelling strings.
"""

from __future__ import annotations

from typing import Final

__all__ = [
    "ACTION",
    "ACTION_NAMES",
    "ARM_CODES",
    "DECISION",
    "MAX_GRASPS",
    "METADATA_CONFIG",
    "METADATA_EPISODE",
    "METADATA_VERSIONS",
    "NEXT_DONE",
    "NEXT_REACHABLE",
    "NEXT_REWARD",
    "NEXT_REWARD_TERMS",
    "NEXT_SUCCESS",
    "NEXT_TERMINATED",
    "NEXT_TRUNCATED",
    "OBS_CAMERA_INTRINSICS",
    "OBS_CAMERA_POSE",
    "OBS_DEPTH",
    "OBS_IMAGE_TOP",
    "OBS_MASK",
    "OBS_STATE",
    "PRIMITIVE_CODES",
    "RECORDING_PROFILE",
    "SCHEMA",
    "TASK_STRINGS",
    "TOPIC",
]

RECORDING_PROFILE: Final = "garmentfw"
"""MCAP header profile of garmentfw episode files."""


class TOPIC:
    """MCAP topic names (ROS style).

    Topics marked *reader* are what :mod:`garmentfw.record.reader` needs to rebuild core records;
    the others are for viewing in Foxglove.
    """

    RGB: Final = "/camera/top/rgb"
    """foxglove.RawImage rgb8 of each observation (and of dense frames that carry an image)."""
    DEPTH: Final = "/camera/top/depth"
    """foxglove.RawImage 32FC1, metres along the optical axis (*reader*)."""
    MASK: Final = "/camera/top/mask"
    """foxglove.RawImage mono8, 255 on the garment (*reader*)."""
    CALIBRATION: Final = "/camera/top/calibration"
    """foxglove.CameraCalibration of the top camera."""
    PARTICLES: Final = "/cloth/particles"
    """foxglove.PointCloud of the cloth particles, metres, world frame (*reader*)."""
    MESH: Final = "/cloth/mesh"
    """foxglove.SceneUpdate: the cloth as a triangle list, world frame (when the state has triangles)."""
    TF: Final = "/tf"
    """foxglove.FrameTransforms: world, table, camera, arm bases, pickers and robot links."""
    JOINT_STATES: Final = "/robot/joint_states"
    """foxglove.JointStates of both arms, radians."""
    PICKERS: Final = "/robot/pickers"
    """foxglove.SceneUpdate: a 4 cm sphere at each picker of a dense frame (either rig), world frame."""
    KEYPOINTS: Final = "/garment/keypoints"
    """foxglove.ImageAnnotations: garment keypoints in the top image."""
    KEYPOINTS_3D: Final = "/garment/keypoints_3d"
    """foxglove.SceneUpdate: one sphere per keypoint, world frame."""
    VALUE_MAP: Final = "/policy/value_map"
    """foxglove.RawImage 32FC1: the value map the action was chosen from (*reader*)."""
    ACTION: Final = "/policy/action"
    """JSON: primitive, picks/places in pixels and world, rotation, scale, value (*reader*)."""
    ACTION_3D: Final = "/policy/action_3d"
    """foxglove.SceneUpdate: the action's picks (spheres) and places (cubes), green when the arms
    could follow it, red and labelled ``unreachable`` when not."""
    LOG: Final = "/log"
    """foxglove.Log: a warning for each unreachable action, and how the episode ended."""
    METRICS: Final = "/metrics"
    """JSON: the step's metrics, reward terms, reward, terminated, truncated, done, reachable and
    the primitive's info; closes a step (*reader*)."""
    SAMPLE: Final = "/garmentfw/sample"
    """JSON: one per observation or dense frame; its MCAP ``sequence`` ties the images,
    point cloud and value map of the same sample together (*reader*)."""
    STATIC: Final = "/garmentfw/static"
    """JSON: what observations share (the garment target, the reach maps, the mesh triangles),
    written when it first appears or changes; observations name it by ``static`` (*reader*)."""


class SCHEMA:
    """Schema names. Foxglove recognises its types only by these exact names."""

    RAW_IMAGE: Final = "foxglove.RawImage"
    CAMERA_CALIBRATION: Final = "foxglove.CameraCalibration"
    POINT_CLOUD: Final = "foxglove.PointCloud"
    FRAME_TRANSFORMS: Final = "foxglove.FrameTransforms"
    JOINT_STATES: Final = "foxglove.JointStates"
    IMAGE_ANNOTATIONS: Final = "foxglove.ImageAnnotations"
    SCENE_UPDATE: Final = "foxglove.SceneUpdate"
    LOG: Final = "foxglove.Log"
    ACTION: Final = "garmentfw.PrimitiveAction"
    METRICS: Final = "garmentfw.StepMetrics"
    SAMPLE: Final = "garmentfw.Sample"
    STATIC: Final = "garmentfw.Static"


METADATA_EPISODE: Final = "garmentfw.episode"
"""Metadata record: episode id, seed, task id, garment, the task as JSON, git revision."""
METADATA_CONFIG: Final = "garmentfw.config"
"""Metadata record: the resolved configuration (key ``json``)."""
METADATA_VERSIONS: Final = "garmentfw.versions"
"""Metadata record: distribution name -> version."""

# ---- LeRobot dataset features --------------------------------------------------------------

OBS_IMAGE_TOP: Final = "observation.images.top"
"""(H, W, 3) uint8 top camera image (``image`` or ``video`` feature)."""
OBS_DEPTH: Final = "observation.depth"
"""(H, W, 1) depth image in LeRobot's depth convention (``info.is_depth_map``): float32 metres,
stored losslessly (raw TIFF); ``LeRobotDataset`` returns (1, H, W) float32 millimetres by default,
metres with ``depth_output_unit="m"``."""
OBS_MASK: Final = "observation.images.mask"
"""(H, W, 3) uint8 garment mask of the observation acted on: 255 on the garment, 0 elsewhere, in
every channel. An image feature (always PNG, lossless, also with videos), so LeRobot's
policies take it as a camera view; any channel above half its range is the mask, exactly."""
OBS_CAMERA_INTRINSICS: Final = "observation.camera.intrinsics"
"""(9,) float32 pinhole intrinsics K of the observation's camera, row-major 3x3, pixels."""
OBS_CAMERA_POSE: Final = "observation.camera.world_from_camera"
"""(16,) float32 pose of the observation's camera in the world, row-major 4x4, metres."""
DECISION: Final = "decision"
"""(1,) bool, true on the frame of the observation the policy acted on, false on the dense
frames that follow it. Bookkeeping, not an observation: outside ``observation.``, where
LeRobot's trainers take every feature as a policy input."""
OBS_STATE: Final = "observation.state"
"""float32 joint angles of every arm in sorted arm-name order, radians."""
ACTION: Final = "action"
"""float32 primitive action vector, layout :data:`ACTION_NAMES`."""
NEXT_REWARD: Final = "next.reward"
"""(1,) float32 reward of the step."""
NEXT_REWARD_TERMS: Final = "next.reward_terms"
"""(T,) float32 numeric raw reward terms of the step, in the sorted order of the feature's
``names`` (fixed by the dataset's first step; ``["none"]`` and a 0 when it has none)."""
NEXT_DONE: Final = "next.done"
"""(1,) bool, the episode ends after this frame: ``next.terminated or next.truncated``."""
NEXT_TERMINATED: Final = "next.terminated"
"""(1,) bool, the task's success condition ended the episode (Gymnasium's ``terminated``)."""
NEXT_TRUNCATED: Final = "next.truncated"
"""(1,) bool, the step limit ended the episode without success (Gymnasium's ``truncated``)."""
NEXT_REACHABLE: Final = "next.reachable"
"""(1,) bool, false when the arms could not follow the whole trajectory of this frame's action."""
NEXT_SUCCESS: Final = "next.success"
"""(1,) bool, the task counts as solved after this step."""

MAX_GRASPS: Final = 2
"""Grasp slots in the action vector (dual-arm)."""

PRIMITIVE_CODES: Final = {"fling": 0, "pick_place": 1, "fold_step": 2}
"""Action vector ``primitive`` entry for each :class:`garmentfw.types.PrimitiveKind` value."""
ARM_CODES: Final = {"": -1, "left": 0, "right": 1}
"""Action vector ``arm_<i>`` entry: -1 unassigned (the primitive chooses), 0 left, 1 right."""


def _action_names() -> list[str]:
    names = ["primitive", "num_grasps"]
    names += [f"arm_{i}" for i in range(MAX_GRASPS)]
    for what in ("pick", "place"):
        for i in range(MAX_GRASPS):
            names += [f"{what}_{i}.x_m", f"{what}_{i}.y_m", f"{what}_{i}.z_m"]
    for what in ("pick", "place"):
        for i in range(MAX_GRASPS):
            names += [f"{what}_{i}.row_px", f"{what}_{i}.col_px"]
    names += ["rotation_rad", "scale"]
    return names


ACTION_NAMES: Final[list[str]] = _action_names()
"""Entries of the ``action`` vector (26). Unused grasp slots and a fling's places are 0; unknown
pixels are -1; unknown rotation 0 and scale 1. See docs/recording.md."""

TASK_STRINGS: Final = {
    "long_sleeve": "unfold the long sleeve",
    "pants": "unfold the pants",
    "skirt": "unfold the skirt",
    "tshirt": "unfold the t-shirt",
    "towel": "unfold the towel",
}
"""Natural-language task string of each garment category (LeRobot ``task``)."""
