"""Exporting recorded episodes: MCAP -> LeRobot v3 datasets.

Names load on first access; lerobot (and torch) only when a dataset is written.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "DatasetBuilder": "garmentfw.export.lerobot",
    "LeRobotSink": "garmentfw.export.sink",
    "Layout": "garmentfw.export.frames",
    "action_vector": "garmentfw.export.frames",
    "episode_frames": "garmentfw.export.frames",
    "export_lerobot": "garmentfw.export.lerobot",
    "layout_of": "garmentfw.export.frames",
    "task_string": "garmentfw.export.frames",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'garmentfw.export' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
