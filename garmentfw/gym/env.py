"""``garmentfw/Unfold-v0``: one garmentfw episode, step by step, as a Gymnasium environment.

A step is one decision of the evaluation loop (:func:`garmentfw.rollout.run_episode`), through
the same step function (:func:`garmentfw.rollout.step.take_step`): the action decodes to a
primitive action, the primitive executes it on the simulator, the metrics measure the state
after it, the reward scores the transition. A step after which the
success condition holds is ``terminated``; the ``max_steps``-th step of an episode that never
succeeds is ``truncated``, and so is a step after which no action of the environment's
primitives is valid (the loop's ``stopped``). See docs/gym.md.
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium
import numpy as np
from gymnasium.error import ResetNeeded

from garmentfw.config.schema import OnDiverge
from garmentfw.core import TaskSet
from garmentfw.errors import ConfigError
from garmentfw.gym.actions import MapAction, decode, encode, parse_action
from garmentfw.gym.components import EnvComponents, build_components
from garmentfw.gym.config import InvalidAction, UnfoldEnvConfig, config_from_arguments
from garmentfw.gym.spaces import ObservationEncoder, action_space
from garmentfw.rollout import measure, take_step
from garmentfw.spatial import ActionMasks, observation_masks, transform_set
from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind, TaskSpec

__all__ = ["UnfoldEnv"]

RENDER_MODES = ("rgb_array",)


class UnfoldEnv(gymnasium.Env[dict[str, Any], dict[str, Any]]):
    """Unfold a garment with spatial-action-map actions on any registered simulator.

    Args:
        config: The settings (defaults: :class:`UnfoldEnvConfig`'s).
        render_mode: None or ``rgb_array`` (:meth:`render` returns the last observation's
            colour image).
        **arguments: Fields of :class:`UnfoldEnvConfig` that replace those of ``config``
            (``sim="fake"``, ``max_steps=3``), as ``gymnasium.make`` passes them.

    Raises:
        ConfigError: An unknown argument, component name or field, or a value out of range.

    """

    metadata: dict[str, Any] = {"render_modes": list(RENDER_MODES), "render_fps": 1}  # noqa: RUF012

    def __init__(self, config: UnfoldEnvConfig | None = None, *, render_mode: str | None = None,
                 **arguments: Any) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ConfigError(f"render_mode = {render_mode!r} is not supported; use 'rgb_array' or None")
        self.config = config_from_arguments(config, arguments)
        self.render_mode = render_mode
        self.transforms = transform_set(self.config.transforms)
        self._encoder = ObservationEncoder(
            image_size=self.transforms.image_size, max_depth_m=self.config.max_depth_m,
            privileged=self.config.privileged, max_particles=self.config.max_particles,
            max_keypoints=self.config.max_keypoints)
        self._parts: EnvComponents = build_components(self.config)
        self.primitive_kinds: tuple[PrimitiveKind, ...] = self._parts.kinds
        """Primitive of each value of the action's ``primitive`` index."""
        self.observation_space = self._encoder.space()
        self.action_space = action_space(self.primitive_kinds, self.transforms)
        self.task: TaskSpec | None = None
        """The current episode's task (None before the first reset)."""
        self.observation: Observation | None = None
        """The current garmentfw observation, with its camera, arms and state (None before reset)."""
        self._masks: ActionMasks | None = None
        self._metrics: dict[str, float] = {}
        self._steps = 0
        self._done = False
        self._closed = False

    # -- episode ---------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[dict[str, Any], dict[str, Any]]:
        """Start an episode on a task of the task sampler.

        The task is drawn by the sampler from the environment's generator (seeded by ``seed``),
        so the same seed gives the same task and observation. ``options``: ``task_index`` (the
        task of that index of an ordered task set, e.g. the stored test tasks in evaluation
        order) or ``task`` (a :class:`garmentfw.types.TaskSpec`).
        """
        super().reset(seed=seed)
        self.observation, self._masks = None, None  # no step on a stale state if the reset fails
        task = self._choose_task(options or {})
        observation = self._parts.sim.reset(task)
        self._encoder.check(observation, task.task_id)
        self.task, self._steps, self._done = task, 0, False
        self._set_state(observation, measure(self._parts.metrics, task, observation))
        info: dict[str, Any] = {"task_id": task.task_id, "step": 0, "metrics": dict(self._metrics),
                                "valid_action_count": self._valid_count()}
        if self.config.privileged:
            info["keypoint_names"] = self._encoder.keypoint_names(observation)
        return self._encoder.encode(observation), info

    def step(self, action: dict[str, Any]) -> tuple[dict[str, Any], SupportsFloat, bool, bool, dict[str, Any]]:
        """Decode, check and execute one action; measure and score the state after it."""
        if self.observation is None or self.task is None or self._masks is None:
            raise ResetNeeded("call env.reset() before env.step()")
        if self._done:
            raise ResetNeeded("the episode ended (terminated or truncated); call env.reset()")
        chosen = parse_action(action, self.primitive_kinds, self.transforms)
        before, task = self.observation, self.task
        decoded = decode(self.transforms, before, self._masks, chosen)
        valid = chosen.valid(self._masks)
        outcome = None
        if valid or self.config.invalid_action is InvalidAction.EXECUTE:
            outcome = take_step(sim=self._parts.sim, primitive=self._parts.primitives[chosen.kind],
                                action=decoded, task=task, before=before, metrics=self._parts.metrics,
                                reward=self._parts.reward, success=None,
                                stop_on_divergence=self.config.on_diverge is OnDiverge.STOP)
        stopped = outcome.diverged if outcome is not None else ""
        executed = outcome is not None and not stopped
        reachable = outcome.reachable if outcome is not None else False
        if outcome is not None and executed:
            values, terms, reward = dict(outcome.metrics), outcome.terms, outcome.reward
            self._set_state(outcome.after, values)
        else:  # the state did not change: the terms of before -> before, so every step has the same keys
            values = dict(self._metrics)
            terms = self._parts.reward(task, before, before)[1]
            reward = 0.0 if stopped else -self.config.invalid_penalty
        self._steps += 1
        success = self._parts.success is not None and self._parts.success(values)
        valid_count = self._valid_count()
        if not stopped and not success and valid_count == 0:
            stopped = "no valid action: every action of the env's primitives is masked out"
        terminated = bool(success)
        truncated = not terminated and (self._steps >= self.config.max_steps or bool(stopped))
        self._done = terminated or truncated
        info = self._step_info(chosen, decoded, values=values, terms=terms, valid=valid,
                               executed=executed, reachable=reachable, stopped=stopped,
                               valid_count=valid_count, success=bool(success))
        return self._encoder.encode(self.observation), reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """The last observation's (H, W, 3) uint8 colour image (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            return None
        if self.observation is None:
            raise ResetNeeded("call env.reset() before env.render()")
        return np.array(self.observation.rgb, np.uint8, copy=True)

    def close(self) -> None:
        """Close the simulator (a second call does nothing)."""
        if not self._closed:
            self._closed = True
            self._parts.sim.close()

    # -- for policies and masked learners --------------------------------------------------------
    def valid_actions(self) -> np.ndarray:
        """(P, K, H, W) bool: which actions of the current observation lie inside ``M_t``.

        Index ``[primitive, transform, row, col]``, as the action space; for masked policies
        (flatten it in the order of a flattened action, see docs/gym.md).
        """
        if self._masks is None:
            raise ResetNeeded("call env.reset() before env.valid_actions()")
        return np.stack([self._masks.for_kind(kind) for kind in self.primitive_kinds])

    def encode(self, action: PrimitiveAction) -> dict[str, Any]:
        """The action-space value nearest to a garmentfw world action on the current observation.

        Runs a garmentfw policy in the environment: ``env.step(env.encode(policy.act(env.observation)))``.
        """
        if self.observation is None:
            raise ResetNeeded("call env.reset() before env.encode()")
        return encode(self.transforms, self.primitive_kinds, action, self.observation)

    # -- internals ---------------------------------------------------------------------------------
    def _choose_task(self, options: dict[str, Any]) -> TaskSpec:
        tasks = self._parts.tasks
        unknown = sorted(set(options) - {"task", "task_index"})
        if unknown:
            raise ConfigError(f"unknown reset option '{unknown[0]}'; known: task, task_index")
        if "task" in options:
            if not isinstance(options["task"], TaskSpec):
                raise ConfigError("reset option 'task' must be a garmentfw.types.TaskSpec")
            return options["task"]
        if "task_index" in options:
            index = int(options["task_index"])
            if not isinstance(tasks, TaskSet) or not 0 <= index < len(tasks):
                size = len(tasks) if isinstance(tasks, TaskSet) else 0
                raise ConfigError(f"reset option task_index = {index} is not a task of the env's task "
                                  f"set ({size} tasks); give 0 <= task_index < {size}")
            return tasks[index]
        return tasks.sample(self.np_random)

    def _set_state(self, observation: Observation, values: dict[str, float]) -> None:
        self.observation, self._metrics = observation, dict(values)
        self._masks = observation_masks(self.transforms, observation,
                                        fling_assignments=self.config.fling_assignments)

    def _valid_count(self) -> int:
        assert self._masks is not None
        return int(sum(int(self._masks.for_kind(kind).sum()) for kind in self.primitive_kinds))

    def _step_info(self, chosen: MapAction, decoded: PrimitiveAction, *, values: dict[str, float],
                   terms: Any, valid: bool, executed: bool, reachable: bool, stopped: str,
                   valid_count: int, success: bool) -> dict[str, Any]:
        points_world = np.concatenate([decoded.picks_world, decoded.places_world]
                                      if decoded.places_world is not None else [decoded.picks_world])
        points_pixel = np.concatenate([decoded.picks_pixel, decoded.places_pixel]
                                      if decoded.places_pixel is not None else [decoded.picks_pixel])
        assert self.task is not None
        return {
            "task_id": self.task.task_id, "step": self._steps, "primitive": str(chosen.kind),
            "action_valid": valid, "executed": executed, "reachable": reachable,
            "points_world": np.asarray(points_world, np.float64).reshape(2, 3),
            "points_pixel": np.asarray(points_pixel, np.float64).reshape(2, 2),
            "arms": tuple(decoded.arms or ()),
            "metrics": dict(values), "reward_terms": {str(k): float(v) for k, v in dict(terms).items()},
            "is_success": success, "valid_action_count": valid_count, "stopped": stopped,
        }
