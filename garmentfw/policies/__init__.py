"""Reference policies: ``random`` (valid masked actions) and ``scripted`` (privileged keypoints)."""

from garmentfw.policies.config import RandomPolicyConfig, ScriptedPolicyConfig
from garmentfw.policies.random import RandomPolicy
from garmentfw.policies.scripted import PolicyInputError, ScriptedPolicy, fling_pair

__all__ = [
    "PolicyInputError",
    "RandomPolicy",
    "RandomPolicyConfig",
    "ScriptedPolicy",
    "ScriptedPolicyConfig",
    "fling_pair",
]
