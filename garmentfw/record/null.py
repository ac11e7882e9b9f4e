"""The recorder that records nothing (``recorder=none``)."""

from __future__ import annotations

from pathlib import Path

from garmentfw.types import EpisodeMeta, Frame, StepRecord

__all__ = ["NullSink"]


class NullSink:
    """Implements :class:`garmentfw.core.EpisodeSink` and drops everything."""

    def open(self, meta: EpisodeMeta, directory: Path) -> None:
        """Nothing to open."""

    def frame(self, frame: Frame) -> None:
        """Dropped."""

    def write(self, step: StepRecord) -> None:
        """Dropped."""

    def close(self) -> Path | None:
        """No file."""
        return None
