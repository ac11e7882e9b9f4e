"""Config of the MCAP recorder (imports nothing heavy: the registry loads it at start-up)."""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.validation import at_least, non_negative, validate

__all__ = ["McapSinkConfig"]


@dataclass
class McapSinkConfig:
    """Settings of the MCAP episode recorder (one ``<episode_id>.mcap`` per episode)."""

    compression: str = "zstd"
    """Chunk compression: ``zstd``, ``lz4`` or ``none``."""
    chunk_size_bytes: int = field(default=262_144, metadata=at_least(1, "bytes"))
    """A chunk is closed when it grows past this many bytes, and always at the end of a step."""
    dense_rate_hz: float = field(default=30.0, metadata=non_negative("Hz"))
    """Most dense frames kept per second of simulated time, hertz (0 keeps every frame)."""
    particles: bool = True
    """Record the cloth particles (``/cloth/particles``) of observations and dense frames."""
    mesh: bool = True
    """Record the cloth as a triangle mesh (``/cloth/mesh``) at every observation, when the
    simulator's state carries its triangles."""
    mesh_frames: bool = False
    """Also record the mesh at every dense frame (larger files, smooth mesh playback)."""
    fsync: bool = False
    """Also fsync the file after every step (survives power loss, not only a killed process)."""

    def __post_init__(self) -> None:
        validate(self)
