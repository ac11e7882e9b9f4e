"""Real-world input: a real RGB-D camera's images -> the policy's top-down view -> one action.

``CAMERA.json`` (:mod:`~garmentfw.realworld.camerafile`), the images
(:mod:`~garmentfw.realworld.images`), the depth-aware warp (:mod:`~garmentfw.realworld.warp`),
the decision (:mod:`~garmentfw.realworld.decision`), its picture, and a synthetic table
scene for checks (:mod:`~garmentfw.realworld.synthetic`); ``garmentfw act`` runs
them (docs/realworld.md). Names load on first access: the warp needs NumPy only, the decision
loads the recipe machinery.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.realworld.camerafile import CAMERA_FORMAT as CAMERA_FORMAT
    from garmentfw.realworld.camerafile import RealCamera as RealCamera
    from garmentfw.realworld.camerafile import camera_file_dict as camera_file_dict
    from garmentfw.realworld.camerafile import load_camera_file as load_camera_file
    from garmentfw.realworld.camerafile import parse_camera as parse_camera
    from garmentfw.realworld.decision import CellLayout as CellLayout
    from garmentfw.realworld.decision import RealDecision as RealDecision
    from garmentfw.realworld.decision import action_record as action_record
    from garmentfw.realworld.decision import cell_layout as cell_layout
    from garmentfw.realworld.decision import decide as decide
    from garmentfw.realworld.decision import load_recipe_policy as load_recipe_policy
    from garmentfw.realworld.decision import target_camera as target_camera
    from garmentfw.realworld.figure import decision_figure as decision_figure
    from garmentfw.realworld.images import RealImages as RealImages
    from garmentfw.realworld.images import check_table_plane as check_table_plane
    from garmentfw.realworld.images import depth_to_m as depth_to_m
    from garmentfw.realworld.images import read_images as read_images
    from garmentfw.realworld.images import undistort as undistort
    from garmentfw.realworld.synthetic import Box as Box
    from garmentfw.realworld.synthetic import Disc as Disc
    from garmentfw.realworld.synthetic import TableScene as TableScene
    from garmentfw.realworld.synthetic import look_at_camera as look_at_camera
    from garmentfw.realworld.synthetic import render_scene as render_scene
    from garmentfw.realworld.synthetic import table_pattern as table_pattern
    from garmentfw.realworld.warp import TopDownView as TopDownView
    from garmentfw.realworld.warp import WarpSettings as WarpSettings
    from garmentfw.realworld.warp import table_depth_m as table_depth_m
    from garmentfw.realworld.warp import warp_to_top_down as warp_to_top_down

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
