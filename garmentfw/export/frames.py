"""Core records -> LeRobot frames: feature specs, the action vector and per-step frame dicts.

Pure NumPy (no torch, no lerobot), so the layout can be tested and documented on its own.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from garmentfw.errors import RecordingError
from garmentfw.keys import (
    ACTION,
    ACTION_NAMES,
    ARM_CODES,
    MAX_GRASPS,
    NEXT_DONE,
    NEXT_REACHABLE,
    NEXT_REWARD,
    NEXT_SUCCESS,
    NEXT_TERMINATED,
    NEXT_TRUNCATED,
    OBS_DEPTH,
    OBS_IMAGE_TOP,
    OBS_STATE,
    PRIMITIVE_CODES,
    TASK_STRINGS,
)
from garmentfw.types import EpisodeMeta, Observation, PrimitiveAction, StepRecord

__all__ = ["Layout", "action_vector", "episode_frames", "layout_of", "task_string"]


@dataclass(frozen=True)
class Layout:
    """Shapes of one dataset's features, fixed by its first observation."""

    height: int
    """Image height, pixels."""
    width: int
    """Image width, pixels."""
    arms: tuple[tuple[str, int], ...]
    """(arm name, joint count) in the order of ``observation.state``."""
    use_videos: bool = False
    """Store the top camera as video."""

    def features(self) -> dict[str, dict[str, Any]]:
        """The ``features`` argument of ``LeRobotDataset.create``."""
        state_names = [f"{arm}.joint_{i}.rad" for arm, n in self.arms for i in range(n)] or ["none"]
        return {
            OBS_IMAGE_TOP: {"dtype": "video" if self.use_videos else "image",
                            "shape": (self.height, self.width, 3),
                            "names": ["height", "width", "channels"]},
            # LeRobot's depth convention: float32 metres, written as raw (lossless) TIFF
            OBS_DEPTH: {"dtype": "image", "shape": (self.height, self.width, 1),
                        "names": ["height", "width", "channels"],
                        "info": {"is_depth_map": True, "depth_unit": "m"}},
            OBS_STATE: {"dtype": "float32", "shape": (len(state_names),), "names": state_names},
            ACTION: {"dtype": "float32", "shape": (len(ACTION_NAMES),), "names": list(ACTION_NAMES)},
            NEXT_REWARD: {"dtype": "float32", "shape": (1,), "names": None},
            **{key: {"dtype": "bool", "shape": (1,), "names": None}
               for key in (NEXT_DONE, NEXT_TERMINATED, NEXT_TRUNCATED, NEXT_REACHABLE,
                           NEXT_SUCCESS)},
        }

    def state(self, joints: Mapping[str, np.ndarray]) -> np.ndarray:
        """``observation.state``: joint angles in layout order, radians (0 for a missing arm)."""
        if not self.arms:
            return np.zeros(1, np.float32)
        parts = []
        for arm, count in self.arms:
            values = np.asarray(joints.get(arm, np.zeros(count)), np.float32).ravel()
            if values.size != count:
                raise RecordingError(f"arm '{arm}' has {values.size} joints, the dataset {count}")
            parts.append(values)
        return np.concatenate(parts)


def layout_of(observation: Observation, *, use_videos: bool = False) -> Layout:
    """The layout that ``observation`` (the first of a dataset) fixes."""
    height, width = observation.rgb.shape[:2]
    arms = tuple((arm, int(np.size(q))) for arm, q in sorted(observation.joint_positions.items()))
    return Layout(height=height, width=width, arms=arms, use_videos=use_videos)


def task_string(meta: EpisodeMeta) -> str:
    """LeRobot ``task`` of an episode, e.g. ``unfold the long sleeve``."""
    category = str(meta.task.garment.category)
    return TASK_STRINGS.get(category, f"unfold the {category.replace('_', ' ')}")


def action_vector(action: PrimitiveAction) -> np.ndarray:
    """The float32 ``action`` vector of a primitive action (layout :data:`ACTION_NAMES`)."""
    count = len(action.picks_world)
    if count > MAX_GRASPS:
        raise RecordingError(f"an action with {count} grasps; the dataset holds {MAX_GRASPS}")
    v = dict.fromkeys(ACTION_NAMES, 0.0)
    v["primitive"], v["num_grasps"] = PRIMITIVE_CODES[str(action.kind)], count
    for i in range(MAX_GRASPS):
        v[f"arm_{i}"] = ARM_CODES.get(action.arms[i] if i < len(action.arms) else "", -1)
        for what in ("pick", "place"):
            v[f"{what}_{i}.row_px"] = v[f"{what}_{i}.col_px"] = -1.0
    for what, world, pixel in (("pick", action.picks_world, action.picks_pixel),
                               ("place", action.places_world, action.places_pixel)):
        for i in range(count):
            if world is not None:
                for axis, value in zip(("x_m", "y_m", "z_m"), np.asarray(world)[i], strict=True):
                    v[f"{what}_{i}.{axis}"] = float(value)
            if pixel is not None:
                row, col = np.asarray(pixel)[i]
                v[f"{what}_{i}.row_px"], v[f"{what}_{i}.col_px"] = float(row), float(col)
    choice = action.choice  # no spatial choice: the neutral rotation 0 and scale 1
    v["rotation_rad"] = choice.rotation_rad if choice is not None else 0.0
    v["scale"] = choice.scale if choice is not None else 1.0
    return np.array([v[name] for name in ACTION_NAMES], np.float32)


def _success(step: StepRecord, success_coverage: float) -> bool:
    if "success" in step.metrics:
        return bool(step.metrics["success"])
    return float(step.metrics.get("coverage", 0.0)) >= success_coverage


@dataclass(frozen=True)
class _Outcome:
    """The ``next.*`` values of a frame."""

    reward: float = 0.0
    terminated: bool = False
    truncated: bool = False
    reachable: bool = True
    success: bool = False


def _outcome(step: StepRecord, success: bool, *, last: bool) -> _Outcome:
    """The step's outcome on its last frame; on earlier (dense) frames only its reachability."""
    if not last:
        return _Outcome(reachable=step.reachable)
    return _Outcome(reward=step.reward, terminated=step.terminated, truncated=step.truncated,
                    reachable=step.reachable, success=success)


def _frame(layout: Layout, rgb: np.ndarray, depth: np.ndarray, joints: Mapping[str, np.ndarray],
           action: np.ndarray, outcome: _Outcome, task: str) -> dict[str, Any]:
    if rgb.shape[:2] != (layout.height, layout.width):
        raise RecordingError(f"an image of {rgb.shape[:2]} in a dataset of "
                             f"{(layout.height, layout.width)} images; export such runs separately")
    return {
        OBS_IMAGE_TOP: np.ascontiguousarray(rgb, np.uint8),
        OBS_DEPTH: np.asarray(depth, np.float32).reshape(layout.height, layout.width, 1),
        OBS_STATE: layout.state(joints),
        ACTION: action,
        NEXT_REWARD: np.array([outcome.reward], np.float32),
        NEXT_DONE: np.array([outcome.terminated or outcome.truncated], bool),
        NEXT_TERMINATED: np.array([outcome.terminated], bool),
        NEXT_TRUNCATED: np.array([outcome.truncated], bool),
        NEXT_REACHABLE: np.array([outcome.reachable], bool),
        NEXT_SUCCESS: np.array([outcome.success], bool),
        "task": task,
    }


def episode_frames(meta: EpisodeMeta, steps: Sequence[StepRecord],
                   layout: Layout, *, dense: bool = False,
                   success_coverage: float = 0.9) -> Iterator[dict[str, Any]]:
    """LeRobot frames of one episode.

    One frame per primitive: the observation acted on, the action, and the step's reward,
    terminated, truncated, done, reachable and success. With ``dense``, each primitive's dense
    frames that carry an image follow its decision frame with the same action (depth: the
    decision frame's; reachable on every frame of the primitive, the rest on its last frame only).
    """
    task = task_string(meta)
    for step in steps:
        action = action_vector(step.action)
        success = _success(step, success_coverage)
        dense_frames = [f for f in step.frames if f.rgb is not None] if dense else []
        last = not dense_frames
        yield _frame(layout, step.before.rgb, step.before.depth, step.before.joint_positions,
                     action, _outcome(step, success, last=last), task)
        for k, frame in enumerate(dense_frames):
            last = k == len(dense_frames) - 1
            assert frame.rgb is not None
            yield _frame(layout, frame.rgb, step.before.depth, frame.joint_positions or
                         step.before.joint_positions, action, _outcome(step, success, last=last),
                         task)
