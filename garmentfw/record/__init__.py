"""Episode recording: the MCAP sink, the reader, recovery of truncated files.

Names load on first access (the sink pulls in mcap and protobuf).
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "Episode": "garmentfw.record.reader",
    "LeRobotSinkConfig": "garmentfw.record.config",
    "McapSink": "garmentfw.record.sink",
    "McapSinkConfig": "garmentfw.record.config",
    "Recovery": "garmentfw.record.recover",
    "Scan": "garmentfw.record.integrity",
    "episode_files": "garmentfw.record.reader",
    "iter_episodes": "garmentfw.record.reader",
    "read_episode": "garmentfw.record.reader",
    "recover": "garmentfw.record.recover",
    "scan": "garmentfw.record.integrity",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'garmentfw.record' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
