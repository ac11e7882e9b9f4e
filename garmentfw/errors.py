"""Project exceptions: each message says what was wrong and what to do.

The CLI prints them in one line and exits non-zero.
"""

from __future__ import annotations

__all__ = [
    "CheckpointError",
    "ConfigError",
    "GarmentfwError",
    "Interrupted",
    "MalformedActionError",
    "MissingKeypointsError",
    "NoValidActionError",
    "PluginConflictError",
    "PluginLoadError",
    "RecordingError",
    "SimulationError",
    "StopEpisode",
    "UnknownComponentError",
    "UnreachableError",
]


class GarmentfwError(Exception):
    """Base of every error a user can cause."""


class Interrupted(GarmentfwError):
    """A run stopped by SIGINT or SIGTERM after saving what it had; the message says how to go on."""

    def __init__(self, message: str, *, exit_code: int = 130) -> None:
        super().__init__(message)
        self.exit_code = exit_code
        """The process exit code (130 for SIGINT, 143 for SIGTERM)."""


class PluginConflictError(GarmentfwError):
    """Two distributions register the same component name."""


class PluginLoadError(GarmentfwError):
    """An installed plugin whose entry point cannot be imported."""


class ConfigError(GarmentfwError):
    """A recipe, override or config field that does not compose."""


class UnknownComponentError(ConfigError, KeyError):
    """A component name that no installed plugin registers."""

    def __str__(self) -> str:  # KeyError quotes its message otherwise
        return str(self.args[0]) if self.args else ""


class SimulationError(GarmentfwError):
    """The simulation diverged (NaN, explosion) or was given an invalid asset."""


class RecordingError(GarmentfwError):
    """A recording that cannot be written or read (corrupt, truncated, not MCAP)."""


class CheckpointError(GarmentfwError):
    """A training checkpoint or saved replay buffer that cannot be written or read.

    Corrupt, truncated, incomplete or of another format version: train from another checkpoint.
    """


class MalformedActionError(GarmentfwError, ValueError):
    """An action a primitive cannot run as given, however far the arms reach.

    The wrong number of grasps for the primitive, no place points where it needs them, arms the
    simulator does not have, or one arm for two grasps: fix the policy that made it.
    """


class UnreachableError(GarmentfwError):
    """An arm cannot follow a gripper path (or reach a grasp point) within its joint limits.

    Raised before anything moves: by a primitive whose ``on_unreachable`` is ``error``, and by
    a simulator asked to grasp or move along a path its arm cannot follow. Choose points inside
    the arms' reach (``Observation.reach_maps``, ``Observation.arms``).
    """


class MissingKeypointsError(ConfigError):
    """A folder needs keypoints it was not given (e.g. a detector found them below its confidence).

    The unfold-then-fold policy ends that episode unfolded (the fold counts as failed); a direct
    caller gives every keypoint the folder names.
    """


class StopEpisode(GarmentfwError):
    """A policy ends its episode where it is: it has nothing (more) to do.

    The episode loop records the reason in ``EpisodeResult.stopped``.
    """


class NoValidActionError(StopEpisode):
    """Every action of every primitive is masked out (e.g. the garment left the workspace)."""
