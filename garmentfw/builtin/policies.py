"""The core's reference policies, registered through the same hooks as any plugin."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.policies.config import RandomPolicyConfig, ScriptedPolicyConfig
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_policies() -> dict[str, ComponentFactory]:
    """``random`` and ``scripted``."""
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
    }
