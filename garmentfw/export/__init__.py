"""Exporting recorded episodes: MCAP -> LeRobot v3 datasets.

Names load on first access; lerobot (and torch) only when a dataset is written.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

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
