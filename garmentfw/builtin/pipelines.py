"""The core's composite policies, registered through the same hook as any plugin."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.pipelines.config import UnfoldThenFoldConfig
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_policies() -> dict[str, ComponentFactory]:
    """``policy=unfold_fold``."""
    return {
        "unfold_fold": ComponentFactory(
            target="garmentfw.pipelines.unfold_fold:UnfoldThenFold", config=UnfoldThenFoldConfig,
            summary="unfold with a policy until coverage passes a threshold, then fold from keypoints"),
    }
