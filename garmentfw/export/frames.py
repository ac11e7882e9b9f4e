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
    DECISION,
    MAX_GRASPS,
    NEXT_DONE,
    NEXT_REACHABLE,
    NEXT_REWARD,
    NEXT_REWARD_TERMS,
    NEXT_SUCCESS,
    NEXT_TERMINATED,
    NEXT_TRUNCATED,
    OBS_CAMERA_INTRINSICS,
    OBS_CAMERA_POSE,
    OBS_DEPTH,
    OBS_IMAGE_TOP,
    OBS_MASK,
    OBS_STATE,
    PRIMITIVE_CODES,
    TASK_STRINGS,
)
from garmentfw.rewards import numeric_terms
from garmentfw.types import EpisodeMeta, PrimitiveAction, StepRecord

__all__ = ["Layout", "action_vector", "episode_frames", "layout_of", "task_string"]

_NO_NAMES = ["none"]
"""``names`` of a vector feature that has nothing to hold (a single 0)."""


def _matrix_names(prefix: str, size: int) -> list[str]:
    """Row-major names of a flattened ``size`` x ``size`` matrix: ``k_00``, ``k_01``, ..."""
    return [f"{prefix}_{row}{col}" for row in range(size) for col in range(size)]


@dataclass(frozen=True)
class Layout:
    """Shapes and names of one dataset's features, fixed by its first step."""

    height: int
    """Image height, pixels."""
    width: int
    """Image width, pixels."""
    arms: tuple[tuple[str, int], ...]
    """(arm name, joint count) in the order of ``observation.state``."""
    use_videos: bool = False
    """Store the top camera as video."""
    term_names: tuple[str, ...] = ()
    """Sorted names of the numeric reward terms, the order of ``next.reward_terms``."""

    def features(self) -> dict[str, dict[str, Any]]:
        """The ``features`` argument of ``LeRobotDataset.create``."""
        state_names = [f"{arm}.joint_{i}.rad" for arm, n in self.arms for i in range(n)] or _NO_NAMES
        term_names = list(self.term_names) or _NO_NAMES
        return {
            OBS_IMAGE_TOP: {"dtype": "video" if self.use_videos else "image",
                            "shape": (self.height, self.width, 3),
                            "names": ["height", "width", "channels"]},
            # LeRobot's depth convention: float32 metres, written as raw (lossless) TIFF
            OBS_DEPTH: {"dtype": "image", "shape": (self.height, self.width, 1),
                        "names": ["height", "width", "channels"],
                        "info": {"is_depth_map": True, "depth_unit": "m"}},
            # an image (PNG, lossless: never a video), so that LeRobot's policies take it
            OBS_MASK: {"dtype": "image", "shape": (self.height, self.width, 3),
                       "names": ["height", "width", "channels"]},
            OBS_CAMERA_INTRINSICS: {"dtype": "float32", "shape": (9,),
                                    "names": _matrix_names("k", 3)},
            OBS_CAMERA_POSE: {"dtype": "float32", "shape": (16,), "names": _matrix_names("t", 4)},
            DECISION: {"dtype": "bool", "shape": (1,), "names": None},
            OBS_STATE: {"dtype": "float32", "shape": (len(state_names),), "names": state_names},
            ACTION: {"dtype": "float32", "shape": (len(ACTION_NAMES),), "names": list(ACTION_NAMES)},
            NEXT_REWARD: {"dtype": "float32", "shape": (1,), "names": None},
            NEXT_REWARD_TERMS: {"dtype": "float32", "shape": (len(term_names),),
                                "names": term_names},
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

    def terms(self, step: StepRecord) -> np.ndarray:
        """``next.reward_terms`` of a step: its numeric raw terms in layout order (0 for none).

        Raises:
            RecordingError: The step's term names differ from the dataset's.

        """
        values = numeric_terms(step.reward_terms)
        names = tuple(values)
        if names != self.term_names:
            raise RecordingError(
                f"step {step.index} of episode {step.episode_id!r} has reward terms "
                f"{list(names)}, the dataset's first step {list(self.term_names)}; export runs "
                f"recorded with different rewards into separate datasets")
        if not names:
            return np.zeros(1, np.float32)
        return np.array(list(values.values()), np.float32)


def layout_of(step: StepRecord, *, use_videos: bool = False) -> Layout:
    """The layout that ``step`` (the first of a dataset) fixes: image size, arms, reward terms."""
    observation = step.before
    height, width = observation.rgb.shape[:2]
    arms = tuple((arm, int(np.size(q))) for arm, q in sorted(observation.joint_positions.items()))
    return Layout(height=height, width=width, arms=arms, use_videos=use_videos,
                  term_names=tuple(numeric_terms(step.reward_terms)))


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

    terms: np.ndarray
    """``next.reward_terms``."""
    reward: float = 0.0
    terminated: bool = False
    truncated: bool = False
    reachable: bool = True
    success: bool = False

    def features(self) -> dict[str, np.ndarray]:
        """The frame's ``next.*`` features."""
        return {
            NEXT_REWARD: np.array([self.reward], np.float32),
            NEXT_REWARD_TERMS: self.terms,
            NEXT_DONE: np.array([self.terminated or self.truncated], bool),
            NEXT_TERMINATED: np.array([self.terminated], bool),
            NEXT_TRUNCATED: np.array([self.truncated], bool),
            NEXT_REACHABLE: np.array([self.reachable], bool),
            NEXT_SUCCESS: np.array([self.success], bool),
        }


def _outcome(step: StepRecord, terms: np.ndarray, success: bool, *, last: bool) -> _Outcome:
    """The step's outcome, reward terms included, on its last frame; else reachability only."""
    if not last:
        return _Outcome(terms=np.zeros_like(terms), reachable=step.reachable)
    return _Outcome(terms=terms, reward=step.reward, terminated=step.terminated,
                    truncated=step.truncated, reachable=step.reachable, success=success)


def _shared(layout: Layout, step: StepRecord) -> dict[str, np.ndarray]:
    """What every frame of a step holds: the decision's depth, mask and camera, and the action."""
    before = step.before
    _check_size(layout, before.rgb)
    return {
        OBS_DEPTH: np.asarray(before.depth, np.float32).reshape(layout.height, layout.width, 1),
        OBS_MASK: np.repeat(np.asarray(before.mask, bool)[..., None], 3, axis=2).astype(np.uint8) * 255,
        OBS_CAMERA_INTRINSICS: np.asarray(before.camera.intrinsics, np.float32).reshape(9),
        OBS_CAMERA_POSE: np.asarray(before.camera.world_from_camera, np.float32).reshape(16),
        ACTION: action_vector(step.action),
    }


def _check_size(layout: Layout, rgb: np.ndarray) -> None:
    if rgb.shape[:2] != (layout.height, layout.width):
        raise RecordingError(f"an image of {rgb.shape[:2]} in a dataset of "
                             f"{(layout.height, layout.width)} images; export such runs separately")


def _frame(layout: Layout, shared: Mapping[str, np.ndarray], rgb: np.ndarray,
           joints: Mapping[str, np.ndarray], outcome: _Outcome, task: str, *,
           decision: bool) -> dict[str, Any]:
    _check_size(layout, rgb)
    return {
        OBS_IMAGE_TOP: np.ascontiguousarray(rgb, np.uint8),
        **shared,
        DECISION: np.array([decision], bool),
        OBS_STATE: layout.state(joints),
        **outcome.features(),
        "task": task,
    }


def episode_frames(meta: EpisodeMeta, steps: Sequence[StepRecord],
                   layout: Layout, *, dense: bool = False,
                   success_coverage: float = 0.9) -> Iterator[dict[str, Any]]:
    """LeRobot frames of one episode.

    One frame per primitive (``observation.decision`` true): the observation acted on (image,
    depth, mask, camera), the action, and the step's reward, raw reward terms, terminated,
    truncated, done, reachable and success. With ``dense``, each primitive's dense frames that
    carry an image follow its decision frame with the same action (``observation.decision``
    false; depth, mask and camera: the decision frame's; reachable on every frame of the
    primitive, the other outcomes on its last frame only, 0 and false before).

    Raises:
        RecordingError: A step whose image size or reward terms differ from ``layout``'s.

    """
    task = task_string(meta)
    for step in steps:
        shared = _shared(layout, step)
        terms = layout.terms(step)
        success = _success(step, success_coverage)
        dense_frames = [f for f in step.frames if f.rgb is not None] if dense else []
        yield _frame(layout, shared, step.before.rgb, step.before.joint_positions,
                     _outcome(step, terms, success, last=not dense_frames), task, decision=True)
        for k, frame in enumerate(dense_frames):
            assert frame.rgb is not None
            outcome = _outcome(step, terms, success, last=k == len(dense_frames) - 1)
            yield _frame(layout, shared, frame.rgb,
                         frame.joint_positions or step.before.joint_positions, outcome, task,
                         decision=False)
