"""Config of the LeRobot recorder (imports nothing heavy: the registry loads it at start-up)."""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.validation import at_least, between, validate

__all__ = ["LeRobotSinkConfig"]


@dataclass
class LeRobotSinkConfig:
    """Settings of the recorder that writes a LeRobot v3 dataset during the run."""

    repo_id: str = "garmentfw/episodes"
    """Dataset repository id (``user/name``)."""
    root: str = ""
    """Dataset folder; empty means ``<run_dir>/lerobot/<repo_id>`` (beside ``episodes/``)."""
    fps: int = field(default=1, metadata=at_least(1, "Hz"))
    """Frames per second written into the dataset (one frame per primitive by default), hertz."""
    use_videos: bool = False
    """Store the top camera as AV1 video instead of PNG images."""
    dense: bool = False
    """One frame per dense sample (with an image) instead of one per primitive."""
    success_coverage: float = field(default=0.9, metadata=between(0, 1))
    """Coverage (fraction of the flat area) at or above which ``next.success`` is true, when the
    step's metrics have no ``success`` entry."""

    def __post_init__(self) -> None:
        validate(self)
