"""Spatial action maps for garment manipulation policies.

Rotation x scale transform sets with exact inverses, action decoding, the spatial action
masks of APS-Net's Appendix B, the Action Optimized Module and the shared selection step.
NumPy only at import; torch is loaded by the functions that take tensors.
"""

from garmentfw.spatial.actions import (
    EncodedAction,
    action_offsets_px,
    decode_action,
    encode_action,
    fling_arms,
    nearest_arm,
    pixels_to_world,
)
from garmentfw.spatial.aom import AOM_THRESHOLD_PX, optimize_fling_points, shoulder_keypoints
from garmentfw.spatial.masks import (
    ActionMasks,
    action_masks,
    apply_mask,
    observation_masks,
    paper_reach_radius_px,
    reach_map,
    reach_maps_paper,
    table_homography,
)
from garmentfw.spatial.select import (
    NoValidActionError,
    arms_for,
    sample_valid_action,
    select_action,
    value_map_to_observation,
)
from garmentfw.spatial.transforms import (
    STANDARD,
    SpatialTransform,
    TransformSet,
    known_set,
    known_sets,
    transform_set,
)
from garmentfw.spatial.warp import (
    TransformedObservation,
    lookup_nearest,
    transform_images,
    transform_images_torch,
    transform_observation,
)

__all__ = [
    "EncodedAction",
    "encode_action",
    "AOM_THRESHOLD_PX",
    "STANDARD",
    "ActionMasks",
    "NoValidActionError",
    "SpatialTransform",
    "TransformSet",
    "TransformedObservation",
    "action_masks",
    "action_offsets_px",
    "known_set",
    "known_sets",
    "apply_mask",
    "arms_for",
    "decode_action",
    "fling_arms",
    "lookup_nearest",
    "nearest_arm",
    "observation_masks",
    "optimize_fling_points",
    "paper_reach_radius_px",
    "pixels_to_world",
    "reach_map",
    "reach_maps_paper",
    "sample_valid_action",
    "table_homography",
    "select_action",
    "shoulder_keypoints",
    "transform_images",
    "transform_images_torch",
    "transform_observation",
    "transform_set",
    "value_map_to_observation",
]
