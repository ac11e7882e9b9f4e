"""The built-in primitives: fling, pick_place and fold_step."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.primitives.config import FlingConfig, FoldStepConfig, PickPlaceConfig
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_primitives() -> dict[str, ComponentFactory]:
    """The three primitives of APS-Net and its folding heuristics."""
    return {
        "fling": ComponentFactory(
            target="garmentfw.primitives.fling:Fling", config=FlingConfig,
            summary="dual-arm fling: lift, stretch until taut, swing forward/back, lay down",
        ),
        "pick_place": ComponentFactory(
            target="garmentfw.primitives.pick_place:PickPlace", config=PickPlaceConfig,
            summary="one arm: pick, lift, carry, place, release",
        ),
        "fold_step": ComponentFactory(
            target="garmentfw.primitives.pick_place:FoldStep", config=FoldStepConfig,
            summary="one or two arms pick and place together (folding heuristics)",
        ),
    }
