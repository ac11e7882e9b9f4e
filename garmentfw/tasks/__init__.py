"""Task sets: crumpled ("hard") and perturbed ("easy") tasks, deterministic from seeds.

``GeneratedTaskSampler`` builds training tasks on demand; ``StoredTaskSampler`` loads the
shipped 50-task held-out sets (checksums verified). Initial states are simulated by the cloth
solver (``garmentfw_sapien_cloth.solver.crumple``) and cached by ``InitialStateCache``.
"""

from garmentfw.tasks.cache import InitialStateCache, task_key
from garmentfw.tasks.config import GeneratedTasksConfig, StoredTasksConfig
from garmentfw.tasks.generate import (
    DIFFICULTIES,
    DROP_HEIGHT_M,
    MASS_KG,
    STIFFNESS,
    TRAIN_SHAPES,
    TRANSLATE_M,
    make_task,
    task_seed,
)
from garmentfw.tasks.sampler import GeneratedTaskSampler, StoredTaskSampler
from garmentfw.tasks.store import dataset_dir, load_task_set, save_task_set, set_name

__all__ = [
    "DIFFICULTIES",
    "DROP_HEIGHT_M",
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
    "save_task_set",
    "set_name",
    "task_key",
    "task_seed",
]
