"""Config dataclasses of the task samplers (light: imported by the registry at start-up)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from garmentfw.types import Difficulty, Split
from garmentfw.validation import at_least, positive, validate

__all__ = ["EasyTasksConfig", "GeneratedTasksConfig", "StoredTasksConfig"]


def _check_category(category: str) -> None:
    """``category`` names a registered garment template (built in or a plugin's)."""
    from garmentfw import registry
    from garmentfw.errors import ConfigError, UnknownComponentError
    from garmentfw.registry import ComponentKind

    try:
        registry.get(ComponentKind.GARMENT, category)
    except UnknownComponentError as error:
        raise ConfigError(f"task.category = {category!r}: {error}") from None


@dataclass
class GeneratedTasksConfig:
    """Tasks generated on demand from seeds (training)."""

    category: str = "long_sleeve"
    """Garment category: long_sleeve, pants, skirt, tshirt or towel."""
    split: Split = Split.TRAIN
    """Shape region: ``train`` or ``test``."""
    difficulty: Difficulty = Difficulty.HARD
    """``hard`` (dropped and crumpled) or ``easy`` (small perturbation of the flat pose)."""
    num_tasks: int | None = field(default=None, metadata=at_least(0))
    """Number of distinct tasks (None: the split's size, 2000 train or 50 test; 0: unbounded)."""
    resolution_m: float = field(default=0.02, metadata=positive("m"))
    """Mesh resolution (target edge length), metres."""

    def __post_init__(self) -> None:
        validate(self)
        _check_category(self.category)


@dataclass
class StoredTasksConfig:
    """The stored 50-task held-out test set of a category (checksums verified on load)."""

    category: str = "long_sleeve"
    """Garment category: long_sleeve, pants, skirt, tshirt or towel."""
    difficulty: Difficulty = Difficulty.HARD
    """Difficulty of the stored set: ``hard`` or ``easy``."""
    path: str = ""
    """Task set file; empty: the shipped ``datasets/<category>_test_<difficulty>.npz``."""
    flat: bool = False
    """Start every task's garment flat in its canonical pose instead of its stored crumpled
    state (the same garments, masses and stiffnesses): folding "from a flat garment"."""

    def __post_init__(self) -> None:
        validate(self)
        _check_category(self.category)
        if self.path and not Path(self.path).expanduser().is_file():
            from garmentfw.errors import ConfigError

            raise ConfigError(f"task.path = {self.path!r} is not a file; give a stored task set "
                              "(.npz, garmentfw tasks) or leave it empty for the shipped one")


@dataclass
class EasyTasksConfig(GeneratedTasksConfig):
    """Easy tasks: the flat garment perturbed by one small pick-and-drag (as in Cloth Funnels)."""

    difficulty: Difficulty = Difficulty.EASY
    """``easy`` by default."""
