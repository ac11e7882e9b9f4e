"""Learners register through ``garmentfw_register_learners`` like any other component."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from garmentfw import registry
from garmentfw.errors import UnknownComponentError
from garmentfw.hooks import hookimpl, manager
from garmentfw.registry import ComponentFactory, ComponentKind


@dataclass
class ConstantConfig:
    loss: float = 0.5


class ConstantLearner:
    def __init__(self, config: ConstantConfig) -> None:
        self.config = config

    def update(self, batch):
        return {"mse": self.config.loss}


class ThirdParty:
    """An in-process plugin registering a learner."""

    @hookimpl
    def garmentfw_register_learners(self) -> dict[str, ComponentFactory]:
        return {"constant": ComponentFactory(target=ConstantLearner, config=ConstantConfig,
                                             summary="a learner that learns nothing")}


def test_the_learner_kind_has_its_hook_and_group():
    kind = ComponentKind.LEARNER
    assert (kind.hook, kind.group, kind.singular) == ("garmentfw_register_learners", "learner", "learner")
    assert hasattr(manager.plugin_manager().hook, kind.hook)


def test_a_third_party_learner_is_found_and_built():
    manager.plugin_manager().register(ThirdParty(), name="gfw_tests_learning")
    registry.reset()
    entry = registry.get(ComponentKind.LEARNER, "constant")
    assert entry.factory.summary == "a learner that learns nothing"
    assert registry.build(ComponentKind.LEARNER, "constant", ConstantConfig(loss=2.0)).update({}) == {"mse": 2.0}
    with pytest.raises(UnknownComponentError, match=r"unknown learner 'nosuch'; known learners: .*constant"):
        registry.get(ComponentKind.LEARNER, "nosuch")
