"""Registration of Cloth Funnels' components (hook implementations only; nothing heavy imported)."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory
from garmentfw.spatial.transforms import TransformSet
from garmentfw_cloth_funnels.configuration import ClothFunnelsConfig


@hookimpl
def garmentfw_register_policies() -> dict[str, ComponentFactory]:
    """``policy=cloth_funnels``."""
    return {
        "cloth_funnels": ComponentFactory(
            target="garmentfw_cloth_funnels.policy:ClothFunnelsPolicy", config=ClothFunnelsConfig,
            summary="Cloth Funnels: rigid/deformable factorized value maps, fling or p&p (ICRA 2023)"),
    }


@hookimpl
def garmentfw_register_learners() -> dict[str, ComponentFactory]:
    """``learner=cloth_funnels``."""
    return {
        "cloth_funnels": ComponentFactory(
            target="garmentfw_cloth_funnels.learner:ClothFunnelsLearner", config=ClothFunnelsConfig,
            summary="Cloth Funnels: each encoder regresses the decrease of its distance part"),
    }


@hookimpl
def garmentfw_recipe_search_paths() -> list[str]:
    """The plugin's recipe groups: ``policy=cloth_funnels_cpu``, ``train=cloth_funnels_cpu`` and the rest."""
    return ["pkg://garmentfw_cloth_funnels.recipes"]


@hookimpl
def garmentfw_transform_sets() -> dict[str, TransformSet]:
    """``policy.transforms=cloth_funnels``."""
    from garmentfw_cloth_funnels.configuration import TRANSFORMS

    return {TRANSFORMS.name: TRANSFORMS}
