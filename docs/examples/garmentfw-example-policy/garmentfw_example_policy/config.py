"""Config of the example policy."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class StretchCornerConfig:
    """Settings of :class:`StretchCornerPolicy`."""

    pull_m: float = 0.05
    """How far the picked point is pulled outward, metres."""
    jitter_px: float = 1.0
    """Standard deviation of a random offset of the pick pixel, pixels."""
