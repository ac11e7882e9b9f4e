"""Exporting recorded episodes: MCAP -> LeRobot v3 datasets.

Names load on first access; lerobot (and torch) only when a dataset is written.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.export.config import LeRobotSinkConfig as LeRobotSinkConfig
    from garmentfw.export.frames import Layout as Layout
    from garmentfw.export.frames import action_vector as action_vector
    from garmentfw.export.frames import episode_frames as episode_frames
    from garmentfw.export.frames import layout_of as layout_of
    from garmentfw.export.frames import task_string as task_string
    from garmentfw.export.lerobot import DatasetBuilder as DatasetBuilder
    from garmentfw.export.lerobot import export_lerobot as export_lerobot
    from garmentfw.export.sink import LeRobotSink as LeRobotSink

_EXPORTS = {
    "LeRobotSinkConfig": "garmentfw.export.config",
    "DatasetBuilder": "garmentfw.export.lerobot",
    "LeRobotSink": "garmentfw.export.sink",
    "Layout": "garmentfw.export.frames",
    "action_vector": "garmentfw.export.frames",
    "episode_frames": "garmentfw.export.frames",
    "export_lerobot": "garmentfw.export.lerobot",
    "layout_of": "garmentfw.export.frames",
    "task_string": "garmentfw.export.frames",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
