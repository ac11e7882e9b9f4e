"""Registration: imported by garmentfw through the entry point; imports nothing heavy."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory
from garmentfw_example_policy.config import StretchCornerConfig


@hookimpl
def garmentfw_register_policies() -> dict[str, ComponentFactory]:
    """The ``stretch_corner`` policy."""
    return {
        "stretch_corner": ComponentFactory(
            target="garmentfw_example_policy.policy:StretchCornerPolicy",
            config=StretchCornerConfig,
            summary="pull the garment pixel farthest from the centroid outward (example plugin)",
        )
    }
