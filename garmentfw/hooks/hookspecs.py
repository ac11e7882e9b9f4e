"""The hooks a garmentfw plugin implements.

Each ``garmentfw_register_<kind>s`` hook returns ``{name: factory}`` where a factory is a
:class:`garmentfw.registry.ComponentFactory` (or a plain callable taking no arguments). Factories
must be lazy: registering imports nothing heavy (no torch, no sapien); the target module is
imported only when the component is built.

A plugin is a module (or object) with functions decorated by :data:`hookimpl`, exposed through an
entry point in the ``garmentfw`` group::

    [project.entry-points.garmentfw]
    my_plugin = "my_package.plugin"
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import pluggy

PROJECT = "garmentfw"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)

Factories = Mapping[str, Any]


@hookspec
def garmentfw_register_simulators() -> Factories:
    """Simulators (:class:`garmentfw.core.Simulator`), selected with ``sim=<name>``."""


@hookspec
def garmentfw_register_primitives() -> Factories:
    """Primitives (:class:`garmentfw.core.Primitive`).

    Selected with ``primitive@primitives.<kind>=<name>``.
    """


@hookspec
def garmentfw_register_policies() -> Factories:
    """Policies (:class:`garmentfw.core.Policy`), selected with ``policy=<name>``."""


@hookspec
def garmentfw_register_rewards() -> Factories:
    """Rewards (:class:`garmentfw.core.Reward`), selected with ``reward=<name>``."""


@hookspec
def garmentfw_register_metrics() -> Factories:
    """Metrics (:class:`garmentfw.core.Metric`), listed in ``metrics=[...]``."""


@hookspec
def garmentfw_register_keypoint_detectors() -> Factories:
    """Keypoint detectors (:class:`garmentfw.core.KeypointDetector`), ``keypoints=<name>``."""


@hookspec
def garmentfw_register_folders() -> Factories:
    """Folding planners (:class:`garmentfw.core.Folder`), ``folder=<name>``."""


@hookspec
def garmentfw_register_sinks() -> Factories:
    """Episode sinks (:class:`garmentfw.core.EpisodeSink`), ``recorder=<name>``."""


@hookspec
def garmentfw_register_garments() -> Factories:
    """Garment templates: factories building a mesh from a :class:`garmentfw.types.GarmentSpec`."""


@hookspec
def garmentfw_register_task_samplers() -> Factories:
    """Task samplers (:class:`garmentfw.core.TaskSampler`), selected with ``task=<name>``."""


@hookspec
def garmentfw_register_benchmarks() -> Factories:
    """Benchmarks run by ``garmentfw bench <name>``.

    The target is called with the remaining command-line arguments (``list[str]``) and returns
    an exit code.
    """


@hookspec
def garmentfw_register_learners() -> Factories:
    """Learners (:class:`garmentfw.learning.Learner`), selected with ``learner=<name>``.

    The target builds a learner from its config; it may import torch (it is only called when
    training starts).
    """


@hookspec
def garmentfw_recipe_search_paths() -> Sequence[str]:
    """Extra Hydra search paths holding YAML groups, e.g. ``["pkg://my_package.conf"]``."""


@hookspec
def garmentfw_report_catalogues() -> Mapping[str, Any]:
    """Report catalogues (:class:`garmentfw.report.catalogue.Catalogue`) by name.

    ``garmentfw report --catalogue NAME`` lays its page out by one: a paper's rows, tables and
    numbers, and how a run's config picks its row.
    """


@hookspec
def garmentfw_transform_sets() -> Mapping[str, Any]:
    """Named transform sets (:class:`garmentfw.spatial.TransformSet`) by their ``name``.

    Chosen with ``policy.transforms=<name>``.
    """
