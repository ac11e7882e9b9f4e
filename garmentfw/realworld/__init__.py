"""Real-world input: a real RGB-D camera's images -> the policy's top-down view -> one action.

``CAMERA.json`` (:mod:`~garmentfw.realworld.camerafile`), the images
(:mod:`~garmentfw.realworld.images`), the depth-aware warp (:mod:`~garmentfw.realworld.warp`),
the decision (:mod:`~garmentfw.realworld.decision`), its picture, and a synthetic table
scene for checks (:mod:`~garmentfw.realworld.synthetic`); ``garmentfw act`` runs
them (docs/realworld.md). Names load on first access: the warp needs NumPy only, the decision
loads the recipe machinery.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

_EXPORTS = {
    "CAMERA_FORMAT": "garmentfw.realworld.camerafile",
    "RealCamera": "garmentfw.realworld.camerafile",
    "camera_file_dict": "garmentfw.realworld.camerafile",
    "load_camera_file": "garmentfw.realworld.camerafile",
    "parse_camera": "garmentfw.realworld.camerafile",
    "RealImages": "garmentfw.realworld.images",
    "depth_to_m": "garmentfw.realworld.images",
    "read_images": "garmentfw.realworld.images",
    "undistort": "garmentfw.realworld.images",
    "TopDownView": "garmentfw.realworld.warp",
    "WarpSettings": "garmentfw.realworld.warp",
    "table_depth_m": "garmentfw.realworld.warp",
    "warp_to_top_down": "garmentfw.realworld.warp",
    "CellLayout": "garmentfw.realworld.decision",
    "RealDecision": "garmentfw.realworld.decision",
    "action_record": "garmentfw.realworld.decision",
    "cell_layout": "garmentfw.realworld.decision",
    "check_table_plane": "garmentfw.realworld.images",
    "decide": "garmentfw.realworld.decision",
    "load_recipe_policy": "garmentfw.realworld.decision",
    "target_camera": "garmentfw.realworld.decision",
    "decision_figure": "garmentfw.realworld.figure",
    "Box": "garmentfw.realworld.synthetic",
    "Disc": "garmentfw.realworld.synthetic",
    "TableScene": "garmentfw.realworld.synthetic",
    "look_at_camera": "garmentfw.realworld.synthetic",
    "render_scene": "garmentfw.realworld.synthetic",
    "table_pattern": "garmentfw.realworld.synthetic",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
