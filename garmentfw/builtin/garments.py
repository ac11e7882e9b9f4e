"""Built-in garment templates and task samplers."""

from __future__ import annotations

import dataclasses

from garmentfw.garments.config import GarmentTemplateConfig
from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory
from garmentfw.tasks.config import EasyTasksConfig, GeneratedTasksConfig, StoredTasksConfig

_CATEGORIES = {
    "long_sleeve": "long-sleeve shirt, two layers, 6 keypoints",
    "tshirt": "T-shirt, two layers, 6 keypoints",
    "pants": "pants, two layers, 4 keypoints",
    "skirt": "skirt, two layers, 4 keypoints",
    "towel": "rectangular towel, one layer, 4 corner keypoints",
}


def _config(category: str) -> type:
    """A config dataclass whose default category is ``category``."""
    return dataclasses.make_dataclass(
        f"{category.title().replace('_', '')}TemplateConfig",
        [("category", str, dataclasses.field(default=category))],
        bases=(GarmentTemplateConfig,),
    )


@hookimpl
def garmentfw_register_garments() -> dict[str, ComponentFactory]:
    """One parametric template per category."""
    return {
        name: ComponentFactory(target="garmentfw.garments.factory:GarmentTemplate",
                               config=_config(name), summary=summary)
        for name, summary in _CATEGORIES.items()
    }


@hookimpl
def garmentfw_register_task_samplers() -> dict[str, ComponentFactory]:
    """Crumpled (hard) and easy tasks from seeds, and the stored held-out test sets."""
    return {
        "crumpled": ComponentFactory(
            target="garmentfw.tasks.sampler:GeneratedTaskSampler", config=GeneratedTasksConfig,
            summary="garments dropped from a height and crumpled (hard), generated from seeds"),
        "easy": ComponentFactory(
            target="garmentfw.tasks.sampler:GeneratedTaskSampler", config=EasyTasksConfig,
            summary="flat garments perturbed by one small pick-and-drag, from seeds"),
        "stored": ComponentFactory(
            target="garmentfw.tasks.sampler:StoredTaskSampler", config=StoredTasksConfig,
            summary="the shipped 50-task held-out test set of a category (checksummed)"),
    }
