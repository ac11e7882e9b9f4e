"""Episode recording: the MCAP sink, the reader, recovery of truncated files.

Names load on first access (the sink pulls in mcap and protobuf).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.record.config import McapSinkConfig as McapSinkConfig
    from garmentfw.record.integrity import Scan as Scan
    from garmentfw.record.integrity import scan as scan
    from garmentfw.record.reader import Episode as Episode
    from garmentfw.record.reader import episode_files as episode_files
    from garmentfw.record.reader import iter_episodes as iter_episodes
    from garmentfw.record.reader import read_episode as read_episode
    from garmentfw.record.recover import Recovery as Recovery
    from garmentfw.record.recover import recover as recover
    from garmentfw.record.sink import McapSink as McapSink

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
