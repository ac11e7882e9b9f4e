"""Task sets: crumpled ("hard") and perturbed ("easy") tasks, deterministic from seeds.

``GeneratedTaskSampler`` builds training tasks on demand; ``StoredTaskSampler`` loads the
shipped 50-task held-out sets (checksums verified). Initial states are simulated by the cloth
solver (``garmentfw_sapien_cloth.solver.crumple``) and cached by ``InitialStateCache``. A task's
split, difficulty and crumpling are the records :class:`garmentfw.types.Split`,
:class:`~garmentfw.types.Difficulty` and :data:`~garmentfw.types.Crumple`.
"""

from garmentfw.tasks.cache import InitialStateCache, task_key
from garmentfw.tasks.config import GeneratedTasksConfig, StoredTasksConfig
from garmentfw.tasks.generate import (
    DROP_HEIGHT_M,
    EASY_DRAG_M,
    EASY_LIFT_M,
    EASY_ROTATION_RAD,
    MASS_KG,
    STIFFNESS,
    TRAIN_SHAPES,
    TRANSLATE_M,
    make_task,
    parse_difficulty,
    task_seed,
)
from garmentfw.tasks.sampler import GeneratedTaskSampler, StoredTaskSampler
from garmentfw.tasks.store import dataset_dir, load_task_set, save_task_set, set_name

__all__ = [
    "DROP_HEIGHT_M",
    "EASY_DRAG_M",
    "EASY_LIFT_M",
    "EASY_ROTATION_RAD",
    "MASS_KG",
    "STIFFNESS",
    "TRAIN_SHAPES",
    "TRANSLATE_M",
    "GeneratedTaskSampler",
    "GeneratedTasksConfig",
    "InitialStateCache",
    "StoredTaskSampler",
    "StoredTasksConfig",
    "dataset_dir",
    "load_task_set",
    "make_task",
    "parse_difficulty",
    "save_task_set",
    "set_name",
    "task_key",
    "task_seed",
]
