"""Task specs deterministic from (category, split, difficulty, index): shape, mass, crumpling.

Ranges follow the paper (APS-Net, Appendix): mass in [0.2, 2.0] kg, stiffness in [0.85, 0.95],
drop height in [0.6, 1.6] m, translation by [0, 0.25] m, random rotation. Easy tasks (as in Cloth
Funnels) lift one particle by [0.05, 0.15] m and drag it by [0.05, 0.20] m, rotated by at most
30 degrees. Each difficulty's crumpling is a record of :mod:`garmentfw.types`
(:class:`~garmentfw.types.CrumpleDrop`, :class:`~garmentfw.types.CrumpleDrag`).
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable

import numpy as np

from garmentfw.errors import ConfigError
from garmentfw.garments import TEST_SHAPES, build_mesh, parse_split, sample_spec, template
from garmentfw.types import Crumple, CrumpleDrag, CrumpleDrop, Difficulty, Split, TaskSpec
from garmentfw.validation import parse_choice

__all__ = [
    "DROP_HEIGHT_M",
    "EASY_DRAG_M",
    "EASY_LIFT_M",
    "EASY_ROTATION_RAD",
    "MASS_KG",
    "STIFFNESS",
    "TRAIN_SHAPES",
    "TRAIN_TASKS",
    "TRANSLATE_M",
    "make_task",
    "parse_difficulty",
    "task_seed",
]

MASS_KG = (0.2, 2.0)
"""Total garment mass range, kilograms."""
STIFFNESS = (0.85, 0.95)
"""Dimensionless stiffness range (mapped by the solver to bending compliance)."""
DROP_HEIGHT_M = (0.6, 1.6)
"""Height of the lifted particle before the drop (hard tasks), metres."""
TRANSLATE_M = (0.0, 0.25)
"""Length of the random translation after settling, metres."""
EASY_LIFT_M = (0.05, 0.15)
"""Lift of the single perturbing pick (easy tasks), metres."""
EASY_DRAG_M = (0.05, 0.20)
"""Drag length of the perturbing pick (easy tasks), metres."""
EASY_ROTATION_RAD = math.radians(30.0)
"""Largest rotation of an easy task, radians (hard tasks: any rotation)."""
TRAIN_SHAPES = 4000
"""Distinct training shapes a training task draws from."""
TRAIN_TASKS = 2000
"""Training tasks per category and difficulty (the paper's 2000)."""


def parse_difficulty(difficulty: Difficulty | str) -> Difficulty:
    """``difficulty`` as a :class:`Difficulty` (ConfigError lists the known ones)."""
    return parse_choice(Difficulty, difficulty, "difficulty")


def task_seed(category: str, split: Split | str, difficulty: Difficulty | str, index: int) -> int:
    """The stable 63-bit seed of a task (independent of Python's hash randomisation)."""
    key = zlib.crc32(f"{category}/{split}/{difficulty}".encode())
    return int(np.random.default_rng([key, index]).integers(0, 2**63 - 1))


def make_task(
    category: str,
    split: Split | str,
    index: int,
    *,
    difficulty: Difficulty | str = Difficulty.HARD,
    resolution_m: float = 0.02,
) -> TaskSpec:
    """The ``index``-th task of a (category, split, difficulty); the same inputs, the same task.

    Test task ``i`` uses held-out shape ``i``; training tasks draw one of ``TRAIN_SHAPES`` shapes.

    Raises:
        ConfigError: Unknown category, split or difficulty, or a test index >= 50.

    """
    tpl = template(category)
    split, difficulty = parse_split(split), parse_difficulty(difficulty)
    if split is Split.TEST and not 0 <= index < TEST_SHAPES:
        raise ConfigError(f"test task index {index} out of range [0, {TEST_SHAPES})")
    cat = str(tpl.category)
    seed = task_seed(cat, split, difficulty, index)
    rng = np.random.default_rng(seed)
    shape = index if split is Split.TEST else int(rng.integers(0, TRAIN_SHAPES))
    garment = sample_spec(cat, split, shape, resolution_m=resolution_m)
    mass = float(rng.uniform(*MASS_KG))
    stiffness = float(rng.uniform(*STIFFNESS))
    direction = rng.uniform(0.0, 2.0 * math.pi)
    dist = float(rng.uniform(*TRANSLATE_M))
    lift_particle = int(rng.integers(0, build_mesh(garment).particle_count))
    translate = (dist * math.cos(direction), dist * math.sin(direction))
    crumple = _DRAW[difficulty](rng, lift_particle, translate)
    return TaskSpec(
        task_id=f"{cat}/{split}/{difficulty}/{index:05d}", seed=seed, garment=garment,
        difficulty=difficulty, mass_kg=mass, stiffness=stiffness, crumple=crumple,
    )


def _drop(rng: np.random.Generator, lift_particle: int,
          translate: tuple[float, float]) -> CrumpleDrop:
    """A hard task's drop: any rotation, a drop height from ``DROP_HEIGHT_M``."""
    rotation = float(rng.uniform(-math.pi, math.pi))
    height = float(rng.uniform(*DROP_HEIGHT_M))
    return CrumpleDrop(lift_particle=lift_particle, drop_height_m=height, rotation_rad=rotation,
                       translate_x_m=translate[0], translate_y_m=translate[1])


def _drag(rng: np.random.Generator, lift_particle: int,
          translate: tuple[float, float]) -> CrumpleDrag:
    """An easy task's pick-and-drag: a small rotation, lift and drag in any direction."""
    direction = rng.uniform(0.0, 2.0 * math.pi)
    drag = float(rng.uniform(*EASY_DRAG_M))
    rotation = float(rng.uniform(-EASY_ROTATION_RAD, EASY_ROTATION_RAD))
    lift = float(rng.uniform(*EASY_LIFT_M))
    return CrumpleDrag(lift_particle=lift_particle, lift_m=lift, drag_x_m=drag * math.cos(direction),
                       drag_y_m=drag * math.sin(direction), rotation_rad=rotation,
                       translate_x_m=translate[0], translate_y_m=translate[1])


_DRAW: dict[Difficulty, Callable[[np.random.Generator, int, tuple[float, float]], Crumple]] = {
    Difficulty.HARD: _drop, Difficulty.EASY: _drag}
"""How each difficulty draws its crumpling (after the draws all tasks share, in ``make_task``)."""
