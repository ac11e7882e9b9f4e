"""Task specs deterministic from (category, split, difficulty, index): shape, mass, crumpling.

Ranges follow the paper (APS-Net, Appendix): mass in [0.2, 2.0] kg, stiffness in [0.85, 0.95],
drop height in [0.6, 1.6] m, translation by [0, 0.25] m, random rotation.
"""

from __future__ import annotations

import math
import zlib

import numpy as np

from garmentfw.errors import ConfigError
from garmentfw.garments import TEST_SHAPES, sample_spec, template
from garmentfw.types import TaskSpec

__all__ = [
    "DIFFICULTIES",
    "DROP_HEIGHT_M",
    "MASS_KG",
    "STIFFNESS",
    "TRAIN_SHAPES",
    "TRANSLATE_M",
    "TRAIN_TASKS",
    "make_task",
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
DIFFICULTIES = ("hard", "easy")
"""Known difficulties."""


def task_seed(category: str, split: str, difficulty: str, index: int) -> int:
    """The stable 63-bit seed of a task (independent of Python's hash randomisation)."""
    key = zlib.crc32(f"{category}/{split}/{difficulty}".encode())
    return int(np.random.default_rng([key, index]).integers(0, 2**63 - 1))


def make_task(
    category: str,
    split: str,
    index: int,
    *,
    difficulty: str = "hard",
    resolution_m: float = 0.02,
) -> TaskSpec:
    """The ``index``-th task of a (category, split, difficulty); the same inputs, the same task.

    Test task ``i`` uses held-out shape ``i``; training tasks draw one of ``TRAIN_SHAPES`` shapes.

    Raises:
        ConfigError: Unknown category, split or difficulty, or a test index >= 50.

    """
    tpl = template(category)
    if difficulty not in DIFFICULTIES:
        raise ConfigError(f"unknown difficulty {difficulty!r}; use one of {DIFFICULTIES}")
    if split == "test" and not 0 <= index < TEST_SHAPES:
        raise ConfigError(f"test task index {index} out of range [0, {TEST_SHAPES})")
    cat = tpl.category.value
    seed = task_seed(cat, split, difficulty, index)
    rng = np.random.default_rng(seed)
    shape = index if split == "test" else int(rng.integers(0, TRAIN_SHAPES))
    garment = sample_spec(cat, split, shape, resolution_m=resolution_m)
    mass = float(rng.uniform(*MASS_KG))
    stiffness = float(rng.uniform(*STIFFNESS))
    spec_count = _particle_count_hint(garment)
    direction = rng.uniform(0.0, 2.0 * math.pi)
    dist = float(rng.uniform(*TRANSLATE_M))
    crumple = {
        "lift_particle": float(rng.integers(0, spec_count)),
        "translate_x_m": dist * math.cos(direction),
        "translate_y_m": dist * math.sin(direction),
    }
    if difficulty == "hard":
        crumple["rotation_rad"] = float(rng.uniform(-math.pi, math.pi))
        crumple["drop_height_m"] = float(rng.uniform(*DROP_HEIGHT_M))
    else:
        drag_dir = rng.uniform(0.0, 2.0 * math.pi)
        drag = float(rng.uniform(*EASY_DRAG_M))
        crumple["rotation_rad"] = float(rng.uniform(-EASY_ROTATION_RAD, EASY_ROTATION_RAD))
        crumple["drop_height_m"] = float(rng.uniform(*EASY_LIFT_M))
        crumple["drag_x_m"] = drag * math.cos(drag_dir)
        crumple["drag_y_m"] = drag * math.sin(drag_dir)
    return TaskSpec(
        task_id=f"{cat}/{split}/{difficulty}/{index:05d}", seed=seed, garment=garment,
        difficulty=difficulty, mass_kg=mass, stiffness=stiffness, crumple=crumple,
    )


def _particle_count_hint(spec: object) -> int:
    from garmentfw.garments import build_mesh

    return build_mesh(spec).particle_count  # type: ignore[arg-type]
