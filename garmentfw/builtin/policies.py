"""The core's policies (reference and composite), registered through the same hooks as any plugin."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.policies.config import RandomPolicyConfig, ScriptedPolicyConfig, UnfoldThenFoldConfig
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_policies() -> dict[str, ComponentFactory]:
    """``random``, ``scripted`` and ``unfold_fold``."""
    return {
        "random": ComponentFactory(
            target="garmentfw.policies.random:RandomPolicy",
            config=RandomPolicyConfig,
            summary="uniform over valid masked fling / pick-and-place actions",
        ),
        "scripted": ComponentFactory(
            target="garmentfw.policies.scripted:ScriptedPolicy",
            config=ScriptedPolicyConfig,
            summary="privileged keypoints: fling at the shoulders, then place keypoints on targets",
        ),
        "unfold_fold": ComponentFactory(
            target="garmentfw.policies.unfold_fold:UnfoldThenFold", config=UnfoldThenFoldConfig,
            summary="unfold with a policy until coverage passes a threshold, then fold from keypoints"),
    }
