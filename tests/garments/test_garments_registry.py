"""Garment templates come from the registry: a plugin's template is used like a built-in one."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw import registry
from garmentfw.errors import ConfigError
from garmentfw.garments import ParamRange, Template, build_mesh, default_spec, template
from garmentfw.garments.build import builtin_template
from garmentfw.hooks import hookimpl, manager
from garmentfw.registry import ComponentFactory
from garmentfw.tasks import make_task


class Scarf:
    """A third-party garment component: a long, narrow towel."""

    def __init__(self) -> None:
        towel = builtin_template("towel")
        self.template = Template(
            "scarf", {"width": ParamRange(1.0, 1.2, "length, m"),
                      "height": ParamRange(0.18, 0.24, "width, m")},
            "width", towel.build, towel.keypoint_names)


class ScarfPlugin:
    @hookimpl
    def garmentfw_register_garments(self) -> dict[str, ComponentFactory]:
        return {"scarf": ComponentFactory(target=Scarf, summary="a scarf")}


@pytest.fixture
def scarf():
    manager.plugin_manager().register(ScarfPlugin(), name="gfw_tests_scarf")
    registry.reset()
    return "scarf"


def test_a_registered_garment_template_builds_meshes_and_tasks(scarf):
    mesh = build_mesh(default_spec(scarf))
    extent = np.ptp(mesh.rest_positions[:, :2], axis=0)
    assert mesh.category == "scarf" and 1.0 <= extent[0] <= 1.2 and 0.18 <= extent[1] <= 0.24
    task = make_task(scarf, "test", 3)
    assert task.garment.category == "scarf" and task.task_id.startswith("scarf/test/")
    assert 1.17 <= task.garment.params["width"] <= 1.2  # the held-out top 15 % of the range


def test_built_in_templates_come_from_the_registry_too(scarf):
    assert template("towel") is builtin_template("towel")
    with pytest.raises(ConfigError, match=r"unknown garment template 'dress'; known garment templates: .*scarf"):
        template("dress")
