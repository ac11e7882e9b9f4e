"""On-disk cache of simulated initial states, keyed by everything that determines them."""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np

from garmentfw.types import TaskSpec, crumple_to_mapping

__all__ = ["InitialStateCache", "task_key"]


def task_key(task: TaskSpec, *, salt: str = "") -> str:
    """Hex digest of the task fields that determine its initial state (plus a solver ``salt``).

    The crumpling enters in its stored form (:func:`garmentfw.types.crumple_to_mapping`), so a
    task keeps its key as the records change shape.
    """
    g = task.garment
    payload = {
        "category": str(g.category), "params": dict(sorted(g.params.items())),
        "resolution_m": g.resolution_m, "difficulty": str(task.difficulty),
        "mass_kg": task.mass_kg, "stiffness": task.stiffness,
        "crumple": crumple_to_mapping(task.crumple), "salt": salt,
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:32]


class InitialStateCache:
    """Initial particle positions of generated tasks, one ``.npy`` file per task."""

    def __init__(self, directory: str | os.PathLike[str] | None = None, *, salt: str = "") -> None:
        """Point the cache at a folder.

        Args:
            directory: Cache folder; ``$GARMENTFW_CACHE/tasks`` or ``~/.cache/garmentfw/tasks``.
            salt: Version string of the solver that produced the states (a new salt, a new cache).

        """
        root = os.environ.get("GARMENTFW_CACHE") or Path.home() / ".cache" / "garmentfw"
        self.directory = Path(directory) if directory else Path(root) / "tasks"
        self.salt = salt

    def get(self, task: TaskSpec) -> np.ndarray | None:
        """Cached (N, 3) float32 positions, or None."""
        path = self.directory / f"{task_key(task, salt=self.salt)}.npy"
        try:
            return np.load(path)
        except (OSError, ValueError):
            return None

    def put(self, task: TaskSpec, positions: np.ndarray) -> None:
        """Store positions atomically (a half-written file is never visible)."""
        self.directory.mkdir(parents=True, exist_ok=True)
        path = self.directory / f"{task_key(task, salt=self.salt)}.npy"
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npy")
        np.save(tmp, np.asarray(positions, np.float32))
        tmp.replace(path)

    def get_or_compute(self, task: TaskSpec,
                       compute: Callable[[TaskSpec], np.ndarray]) -> np.ndarray:
        """The task's own positions, the cached ones, or ``compute(task)`` (then cached)."""
        if task.initial_positions is not None:
            return np.asarray(task.initial_positions, np.float32)
        found = self.get(task)
        if found is None:
            found = np.asarray(compute(task), np.float32)
            self.put(task, found)
        return found
