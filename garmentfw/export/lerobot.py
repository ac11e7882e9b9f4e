"""MCAP episodes -> a LeRobot v3 dataset, through lerobot's own writer API.

``LeRobotDataset.create`` / ``add_frame`` / ``save_episode`` / ``finalize`` write into a hidden
temporary sibling of the destination, renamed into place only when everything succeeded: a failed
export leaves no partial dataset. lerobot imports torch, so it is imported inside functions only.
"""

from __future__ import annotations

import contextlib
import shutil
import uuid
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from garmentfw.errors import GarmentfwError, RecordingError
from garmentfw.export.frames import Layout, episode_frames, layout_of
from garmentfw.types import EpisodeMeta, StepRecord

__all__ = ["ROBOT_TYPE", "DatasetBuilder", "export_lerobot"]

ROBOT_TYPE = "dual_ur5"
"""``robot_type`` written into the dataset's ``meta/info.json``."""


class DatasetBuilder:
    """Writes episodes into a new LeRobot dataset at ``root``; atomic until :meth:`finish`."""

    def __init__(self, root: Path | str, repo_id: str, *, fps: int = 1, use_videos: bool = False,
                 dense: bool = False, success_coverage: float = 0.9) -> None:
        self.root = Path(root)
        if self.root.exists():
            raise RecordingError(f"{self.root} already exists; choose a new OUT_ROOT or --repo-id "
                                 f"(a dataset is never overwritten)")
        self.repo_id = repo_id
        self.fps, self.use_videos, self.dense = fps, use_videos, dense
        self.success_coverage = success_coverage
        self.partial = self.root.with_name(f".{self.root.name}.partial-{uuid.uuid4().hex[:8]}")
        self.layout: Layout | None = None
        self.episodes = 0
        self.frames = 0
        self._dataset: Any = None
        self._made: list[Path] = []

    def _create(self, layout: Layout) -> Any:
        from lerobot.datasets.lerobot_dataset import LeRobotDataset

        parent = self.root.parent
        self._made = [p for p in (parent, *parent.parents) if not p.exists()]
        parent.mkdir(parents=True, exist_ok=True)
        return LeRobotDataset.create(
            repo_id=self.repo_id, fps=self.fps, features=layout.features(), root=self.partial,
            robot_type=ROBOT_TYPE, use_videos=self.use_videos, video_backend="pyav",
        )

    def add_episode(self, meta: EpisodeMeta, steps: Sequence[StepRecord]) -> int:
        """Add one episode (skipped when it has no steps); returns its frame count."""
        if not steps:
            return 0
        if self._dataset is None:
            self.layout = layout_of(steps[0], use_videos=self.use_videos)
            self._dataset = self._create(self.layout)
        assert self.layout is not None
        count = 0
        try:
            for frame in episode_frames(meta, steps, self.layout, dense=self.dense,
                                        success_coverage=self.success_coverage):
                self._dataset.add_frame(frame)
                count += 1
            self._dataset.save_episode()
        except GarmentfwError:
            self._dataset.clear_episode_buffer()
            raise
        except ValueError as error:  # lerobot's feature validation
            self._dataset.clear_episode_buffer()
            raise RecordingError(f"episode {meta.episode_id}: lerobot rejected a frame: "
                                 f"{str(error).splitlines()[0]}") from error
        self.episodes += 1
        self.frames += count
        return count

    def finish(self) -> Path:
        """Finalize the dataset and move it into place; returns its root."""
        if self._dataset is None:
            raise RecordingError(f"no steps to export into {self.root}; record some episodes first")
        self._dataset.finalize()
        self.partial.rename(self.root)
        self._dataset = None
        return self.root

    def abort(self) -> None:
        """Drop everything written so far."""
        if self._dataset is not None:
            with contextlib.suppress(Exception):  # the folder is removed anyway
                self._dataset.finalize()
            self._dataset = None
        shutil.rmtree(self.partial, ignore_errors=True)
        for folder in self._made:  # deepest first; only the folders this export created
            with contextlib.suppress(OSError):
                folder.rmdir()


def export_lerobot(sources: Path | str | Iterable[Path | str], out_root: Path | str, repo_id: str,
                   *, fps: int = 1, use_videos: bool = False, dense: bool = False,
                   success_coverage: float = 0.9) -> DatasetBuilder:
    """Export recorded episodes to the LeRobot dataset ``out_root/repo_id``.

    Args:
        sources: A run directory, a folder of ``.mcap`` files, or episode files.
        out_root: Folder that receives the dataset (at ``out_root/repo_id``).
        repo_id: Dataset id, ``user/name``.
        fps: Dataset frame rate, hertz (one frame per primitive by default).
        use_videos: Store the top camera as AV1 video instead of PNG images.
        dense: One frame per dense sample with an image, after each decision frame.
        success_coverage: Coverage at or above which ``next.success`` is true (when the metrics
            have no ``success`` entry).

    Returns:
        The finished builder (``root``, ``episodes``, ``frames``).

    Raises:
        RecordingError: Bad input files, an existing destination, or nothing to export.

    """
    from garmentfw.record import episode_files, read_episode

    if not repo_id or repo_id.startswith(("/", ".")) or ".." in repo_id.split("/"):
        raise RecordingError(f"invalid --repo-id {repo_id!r}; use the form user/name")
    files = episode_files(sources)
    builder = DatasetBuilder(Path(out_root) / repo_id, repo_id, fps=fps, use_videos=use_videos,
                             dense=dense, success_coverage=success_coverage)
    try:
        for path in files:
            episode = read_episode(path, frames=dense)
            builder.add_episode(episode.meta, episode.steps)
        builder.finish()
    except BaseException:
        builder.abort()
        raise
    return builder
