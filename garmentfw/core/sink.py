"""EpisodeSink: where episodes are recorded."""

from __future__ import annotations

from pathlib import Path
from typing import Protocol, runtime_checkable

from garmentfw.types import EpisodeMeta, Frame, StepRecord


@runtime_checkable
class EpisodeSink(Protocol):
    """Receives an episode step by step; a crash must not lose finished steps."""

    def open(self, meta: EpisodeMeta, directory: Path) -> None:
        """Start an episode; its files go into ``directory``."""
        ...

    def frame(self, frame: Frame) -> None:
        """A dense sample taken while the current primitive runs (may be ignored)."""
        ...

    def write(self, step: StepRecord) -> None:
        """A finished step; durable once this returns."""
        ...

    def close(self) -> Path | None:
        """Finish the episode; returns the file written, if any."""
        ...


@runtime_checkable
class RunSink(EpisodeSink, Protocol):
    """An EpisodeSink whose output belongs to the whole run (a dataset), finished once at the end.

    A run calls :meth:`finish` after its last episode, also when it fails; such a sink cannot be
    shared by several rollout workers.
    """

    def finish(self) -> Path | None:
        """Complete the run's output; returns where it is, if anywhere."""
        ...
