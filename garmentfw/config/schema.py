"""The root config of a run (validated by Hydra as a structured schema)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["RunConfig"]


@dataclass
class RunConfig:
    """Top-level keys of every recipe; the component groups fill the ``Any`` fields."""

    seed: int = 0
    """Run seed: episode i uses tasks and policy randomness derived from (seed, i)."""
    episodes: int = 1
    """Number of episodes."""
    max_steps: int = 10
    """Decisions per episode."""
    dense: bool = False
    """Record frames sampled during each primitive (smooth playback), not only step ends."""
    snapshots: bool = True
    """Write a before/after PNG of each step into ``<run_dir>/snapshots``."""
    metrics: list[str] = field(default_factory=list)
    """Names of the metrics measured on every state."""
    sim: Any = None
    task: Any = None
    policy: Any = None
    reward: Any = None
    recorder: Any = None
    primitives: Any = field(default_factory=dict)
