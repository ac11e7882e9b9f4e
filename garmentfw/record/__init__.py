"""Episode recording: the MCAP sink, the reader, recovery of truncated files.

Names load on first access (the sink pulls in mcap and protobuf).
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

_EXPORTS = {
    "Episode": "garmentfw.record.reader",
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

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
