"""A sink that passes an episode on to another sink (or to none): the base of sink wrappers."""

from __future__ import annotations

from pathlib import Path

from garmentfw.core import EpisodeSink
from garmentfw.types import EpisodeMeta, Frame, StepRecord

__all__ = ["ForwardingSink"]


class ForwardingSink:
    """Forwards ``open``, ``frame``, ``write`` and ``close`` to ``inner`` (None: drops them).

    Subclasses add what they do with a step by overriding :meth:`write` (and calling it).
    """

    def __init__(self, inner: EpisodeSink | None) -> None:
        self.inner = inner

    def open(self, meta: EpisodeMeta, directory: Path) -> None:
        """Start an episode."""
        if self.inner is not None:
            self.inner.open(meta, directory)

    def frame(self, frame: Frame) -> None:
        """Forward a dense frame."""
        if self.inner is not None:
            self.inner.frame(frame)

    def write(self, step: StepRecord) -> None:
        """Forward a step."""
        if self.inner is not None:
            self.inner.write(step)

    def close(self) -> Path | None:
        """Close the inner sink; returns what it wrote."""
        return self.inner.close() if self.inner is not None else None
