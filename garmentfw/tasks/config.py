"""Config dataclasses of the task samplers (light: imported by the registry at start-up)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["EasyTasksConfig", "GeneratedTasksConfig", "StoredTasksConfig"]


@dataclass
class GeneratedTasksConfig:
    """Tasks generated on demand from seeds (training)."""

    category: str = "long_sleeve"
    """Garment category: long_sleeve, pants, skirt, tshirt or towel."""
    split: str = "train"
    """Shape region: ``train`` or ``test``."""
    difficulty: str = "hard"
    """``hard`` (dropped and crumpled) or ``easy`` (small perturbation of the flat pose)."""
    num_tasks: int = 2000
    """Number of distinct tasks drawn from (0: unbounded)."""
    resolution_m: float = 0.02
    """Mesh resolution (target edge length), metres."""


@dataclass
class StoredTasksConfig:
    """The stored 50-task held-out test set of a category (checksums verified on load)."""

    category: str = "long_sleeve"
    """Garment category: long_sleeve, pants, skirt, tshirt or towel."""
    difficulty: str = "hard"
    """Difficulty of the stored set."""
    path: str = ""
    """Task set file; empty: the shipped ``datasets/<category>_test_<difficulty>.npz``."""


@dataclass
class EasyTasksConfig(GeneratedTasksConfig):
    """Easy tasks: the flat garment perturbed by one small pick-and-drag (as in Cloth Funnels)."""

    difficulty: str = "easy"
    """``easy`` by default."""
