"""Registration of APS-Net's components (hook implementations only; nothing heavy imported)."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory
from garmentfw.spatial.transforms import TransformSet
from garmentfw_apsnet.configuration import APSNetConfig


@hookimpl
def garmentfw_register_policies() -> dict[str, ComponentFactory]:
    """``policy=apsnet``."""
    return {
        "apsnet": ComponentFactory(
            target="garmentfw_apsnet.policy:APSNetPolicy", config=APSNetConfig,
            summary="APS-Net: factorized coverage/IoU/keypoint value maps, fling or p&p (ICML 2025)"),
    }


@hookimpl
def garmentfw_register_learners() -> dict[str, ComponentFactory]:
    """``learner=apsnet``."""
    return {
        "apsnet": ComponentFactory(
            target="garmentfw_apsnet.learner:APSNetLearner", config=APSNetConfig,
            summary="APS-Net: each encoder's head of the executed primitive regresses its reward change"),
    }


@hookimpl
def garmentfw_recipe_search_paths() -> list[str]:
    """The plugin's recipe groups: ``policy=apsnet_cpu``, ``train=apsnet_cpu`` and the rest."""
    return ["pkg://garmentfw_apsnet.recipes"]


@hookimpl
def garmentfw_transform_sets() -> dict[str, TransformSet]:
    """``policy.transforms=apsnet``."""
    from garmentfw_apsnet.configuration import TRANSFORMS

    return {TRANSFORMS.name: TRANSFORMS}
