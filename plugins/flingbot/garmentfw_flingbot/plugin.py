"""Registration of FlingBot's components (hook implementations only; nothing heavy imported)."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory
from garmentfw.spatial.transforms import TransformSet
from garmentfw_flingbot.configuration import FlingBotConfig


@hookimpl
def garmentfw_register_policies() -> dict[str, ComponentFactory]:
    """``policy=flingbot``."""
    return {
        "flingbot": ComponentFactory(
            target="garmentfw_flingbot.policy:FlingBotPolicy", config=FlingBotConfig,
            summary="FlingBot: fling only, a residual value network on coverage gain (CoRL 2021)"),
    }


@hookimpl
def garmentfw_register_learners() -> dict[str, ComponentFactory]:
    """``learner=flingbot``."""
    return {
        "flingbot": ComponentFactory(
            target="garmentfw_flingbot.learner:FlingBotLearner", config=FlingBotConfig,
            summary="FlingBot: the executed fling's value regresses the change of coverage"),
    }


@hookimpl
def garmentfw_recipe_search_paths() -> list[str]:
    """The plugin's recipe groups: ``policy=flingbot_cpu``, ``train=flingbot_cpu`` and the rest."""
    return ["pkg://garmentfw_flingbot.recipes"]


@hookimpl
def garmentfw_transform_sets() -> dict[str, TransformSet]:
    """``policy.transforms=flingbot``."""
    from garmentfw_flingbot.configuration import TRANSFORMS

    return {TRANSFORMS.name: TRANSFORMS}
