"""``recorder=lerobot``: write a LeRobot v3 dataset during the run instead of MCAP files.

LeRobot writes whole episodes (``save_episode``) and a dataset becomes readable only after
``finalize()``, which cannot be followed by more episodes. So this recorder keeps the open
episode's steps in memory, saves the episode on :meth:`close`, and finalizes and moves the dataset
into place on :meth:`finish` (called by the runner after the last episode, and at interpreter
exit). A killed run leaves no dataset, only a hidden ``.<name>.partial-*`` folder: record with
``recorder=mcap`` when crash safety matters and export afterwards.
"""

from __future__ import annotations

import atexit
from pathlib import Path

from garmentfw.export.config import LeRobotSinkConfig
from garmentfw.export.lerobot import DatasetBuilder
from garmentfw.types import EpisodeMeta, Frame, StepRecord

__all__ = ["LeRobotSink"]


class LeRobotSink:
    """Implements :class:`garmentfw.core.EpisodeSink`; one dataset for every episode of a run."""

    def __init__(self, config: LeRobotSinkConfig | None = None) -> None:
        self.config = config or LeRobotSinkConfig()
        self._builder: DatasetBuilder | None = None
        self._meta: EpisodeMeta | None = None
        self._steps: list[StepRecord] = []

    @property
    def root(self) -> Path | None:
        """Where the dataset appears on :meth:`finish` (None before the first episode)."""
        return self._builder.root if self._builder else None

    def open(self, meta: EpisodeMeta, directory: Path) -> None:
        """Start an episode; the first one fixes the dataset's place and layout."""
        if self._builder is None:
            c = self.config
            # a run's episodes go to <run_dir>/episodes: put the dataset beside them
            base = Path(directory)
            base = base.parent if base.name == "episodes" else base
            root = Path(c.root) if c.root else base / "lerobot" / c.repo_id
            self._builder = DatasetBuilder(root, c.repo_id, fps=c.fps, use_videos=c.use_videos,
                                           dense=c.dense, success_coverage=c.success_coverage)
            atexit.register(self.finish)
        self._meta, self._steps = meta, []

    def frame(self, frame: Frame) -> None:
        """Dense frames arrive again with their step; nothing to do here."""

    def write(self, step: StepRecord) -> None:
        """Keep the step until the episode closes."""
        self._steps.append(step)

    def close(self) -> Path | None:
        """Save the episode into the dataset; returns where the dataset will appear."""
        if self._builder is None or self._meta is None:
            return None
        self._builder.add_episode(self._meta, self._steps)
        self._meta, self._steps = None, []
        return self._builder.root

    def finish(self) -> Path | None:
        """Finalize the dataset and move it into place (idempotent)."""
        builder, self._builder = self._builder, None
        if builder is None:
            return None
        atexit.unregister(self.finish)
        if builder.episodes == 0:
            builder.abort()
            return None
        return builder.finish()
