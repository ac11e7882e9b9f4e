"""The environment's components, checked and built the way the runner builds a recipe's.

:func:`recipe_node` writes an :class:`~garmentfw.gym.config.UnfoldEnvConfig` as the part of a
recipe it corresponds to (``sim``, ``task``, ``reward``, ``primitives``, ``metrics``,
``max_steps``, ``success``, ``on_diverge``), checked by the recipe checks
(:mod:`garmentfw.config.checks`) before anything is built; every component is then built by
:func:`garmentfw.config.build` from its node, as :class:`garmentfw.rollout.runner.EpisodeRunner`
builds it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

from omegaconf import DictConfig, OmegaConf

from garmentfw.config import build
from garmentfw.config.checks import NONE, check_recipe
from garmentfw.config.schema import SuccessConfig
from garmentfw.core import Metric, Primitive, Reward, Simulator, TaskSampler
from garmentfw.errors import ConfigError
from garmentfw.gym.config import UnfoldEnvConfig
from garmentfw.registry import ComponentKind
from garmentfw.rollout.runner import success_condition
from garmentfw.rollout.step import Success
from garmentfw.rollout.summary import directions_of
from garmentfw.types import PrimitiveKind

__all__ = ["MAP_PRIMITIVES", "EnvComponents", "build_components", "recipe_node"]

MAP_PRIMITIVES = (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
"""The primitives a spatial action map decodes (:func:`garmentfw.spatial.action_offsets_px`)."""


@dataclass(frozen=True, eq=False)
class EnvComponents:
    """The built components of one environment."""

    sim: Simulator
    """The simulator (owned: closed with the environment)."""
    tasks: TaskSampler
    """Where reset draws its tasks from."""
    reward: Reward
    """Scores every step; its raw terms go to ``info["reward_terms"]``."""
    primitives: Mapping[PrimitiveKind, Primitive]
    """Executor of each primitive kind the action may name."""
    kinds: tuple[PrimitiveKind, ...]
    """Primitive kind of each value of the action's ``primitive`` index."""
    metrics: tuple[Metric, ...]
    """Measured after every step."""
    success: Success | None
    """The success condition (None: only ``max_steps`` ends an episode)."""


def _node(value: Any, where: str) -> dict[str, Any]:
    """A component node: ``"fake"`` is shorthand for ``{"name": "fake"}``."""
    if isinstance(value, str):
        return {"name": value}
    if isinstance(value, DictConfig):
        value = OmegaConf.to_container(value, resolve=True)
    if isinstance(value, Mapping):
        return {str(k): v for k, v in value.items()}
    raise ConfigError(f"env {where} = {value!r} is no component; give a registered name or a "
                      f"mapping with 'name' (e.g. {where}={{'name': ..., <field>: ...}})")


def _primitive_nodes(value: Any) -> dict[str, dict[str, Any]]:
    """Recipe slot -> primitive node, from names or from a slot -> node mapping."""
    if isinstance(value, str):
        value = (value,)
    if isinstance(value, Mapping):
        return {str(slot): _node(node, f"primitives.{slot}") for slot, node in value.items()}
    if isinstance(value, Sequence):
        return {str(name): _node(str(name), "primitives") for name in value}
    raise ConfigError(f"env primitives = {value!r}; give primitive names (('fling', 'pick_place')) "
                      "or a recipe slot -> primitive node mapping")


def _success_node(value: Mapping[str, Any] | None) -> dict[str, Any]:
    known = [f.name for f in fields(SuccessConfig)]
    given = dict(value or {})
    unknown = [key for key in given if key not in known]
    if unknown:
        raise ConfigError(f"'{unknown[0]}' is not a field of env success; its fields: {', '.join(known)}")
    return {**{"metric": "", "threshold": SuccessConfig.threshold}, **given}


def recipe_node(config: UnfoldEnvConfig) -> DictConfig:
    """The recipe keys ``config`` corresponds to, as the recipe checks read them.

    Raises:
        ConfigError: A node that is neither a name nor a mapping, or a misspelt success field.

    """
    reward = NONE if config.reward is None else config.reward
    return OmegaConf.create({
        "sim": _node(config.sim, "sim"), "task": _node(config.task, "task"),
        "reward": _node(reward, "reward"), "primitives": _primitive_nodes(config.primitives),
        "metrics": list(config.metrics), "max_steps": config.max_steps,
        "success": _success_node(config.success), "on_diverge": config.on_diverge,
    })


def _map_primitives(nodes: DictConfig) -> dict[PrimitiveKind, Primitive]:
    built: dict[PrimitiveKind, Primitive] = {}
    for slot, node in nodes.items():
        primitive = build(ComponentKind.PRIMITIVE, node)
        kind = PrimitiveKind(primitive.kind)
        if kind not in MAP_PRIMITIVES:
            raise ConfigError(f"env primitives.{slot!s} is a {kind.value} primitive, which a spatial "
                              f"action map cannot choose; use {' and/or '.join(MAP_PRIMITIVES)}")
        if kind in built:
            raise ConfigError(f"env primitives name two {kind.value} primitives; keep one")
        built[kind] = primitive
    if not built:
        raise ConfigError("env primitives is empty; name fling and/or pick_place")
    return built


def build_components(config: UnfoldEnvConfig) -> EnvComponents:
    """Check every node of ``config`` as a recipe's, then build the components (the simulator last).

    Raises:
        ConfigError: A node, field or value the recipe checks refuse (unknown names list the
            known ones), a primitive no spatial action map decodes, or a success metric that
            the metrics do not give.

    """
    cfg = recipe_node(config)
    check_recipe(cfg)
    primitives = _map_primitives(cfg.primitives)
    metrics = tuple(build(ComponentKind.METRIC, {"name": name}) for name in cfg.metrics)
    success = success_condition(cfg.success, directions_of(metrics))
    reward: Reward = build(ComponentKind.REWARD, cfg.reward)
    tasks: TaskSampler = build(ComponentKind.TASK_SAMPLER, cfg.task)
    sim: Simulator = build(ComponentKind.SIMULATOR, cfg.sim)
    kinds = tuple(primitives)
    return EnvComponents(sim=sim, tasks=tasks, reward=reward, primitives=primitives, kinds=kinds,
                         metrics=metrics, success=success)
