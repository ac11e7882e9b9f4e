"""Training transitions: what a learner keeps of one episode step, and their columnar form.

A :class:`Transition` holds the ``before`` observation's images once (never the transformed
images a spatial-action-map policy computes from them: a learner recomputes those), the goal
pose's mask as the same camera sees it where the simulator knows it, the action
as the policy chose it on its transform set (primitive, transform index, transformed pixel),
every numeric raw reward term, the weighted reward and the episode flags.

The columnar form (:data:`Batch`) is a ``dict`` of NumPy arrays with a leading batch axis and
the fixed dtypes of :meth:`TransitionSchema.columns`; the replay buffer stores and samples it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from garmentfw.errors import GarmentfwError
from garmentfw.rewards import numeric_terms
from garmentfw.types import PrimitiveKind, StepRecord

__all__ = [
    "EPISODE_ID_CHARS",
    "KINDS",
    "TERM_PREFIX",
    "Batch",
    "NotATrainingStepError",
    "Transition",
    "TransitionSchema",
    "stack_transitions",
]

type Batch = dict[str, np.ndarray]
"""Column name -> (B, ...) array; names and dtypes from :meth:`TransitionSchema.columns`."""

KINDS: tuple[PrimitiveKind, ...] = tuple(PrimitiveKind)
"""Primitive kinds in the order of their integer code in the ``kind`` column."""
EPISODE_ID_CHARS = 64
"""Longest episode id the ``episode_id`` column holds (fixed-width unicode), characters."""
TERM_PREFIX = "term."
"""Prefix of the reward-term columns: term ``r_c`` is the column ``term.r_c``."""
TRANSFORMED_PIXEL_KEY = "transformed_pixel"
"""Key of ``PrimitiveAction.info`` holding ``[k, row, col]`` (set by
:func:`garmentfw.spatial.decode_action`): :class:`~garmentfw.types.SpatialChoice` carries the
transform but not the pixel."""


class NotATrainingStepError(GarmentfwError, ValueError):
    """A step whose action was not chosen on a transform set cannot train a spatial policy."""


def _transformed_pixel(step: StepRecord) -> tuple[int, int, int]:
    """``(k, row, col)`` of the step's action in its transform set, or a clear error."""
    where = f"step {step.index} of episode {step.episode_id!r}"
    choice = step.action.choice
    if choice is None:
        raise NotATrainingStepError(
            f"{where}: its {step.action.kind} action has no spatial choice "
            "(PrimitiveAction.choice is None), so it names no transform and pixel to learn from; "
            "train on steps of a spatial-action-map policy (actions made by "
            "garmentfw.spatial.select_action / decode_action)")
    raw = step.action.info.get(TRANSFORMED_PIXEL_KEY)
    if raw is None or len(raw) != 3:
        raise NotATrainingStepError(
            f"{where}: its action's info has no '{TRANSFORMED_PIXEL_KEY}' [k, row, col] "
            f"(got {raw!r}); build actions with garmentfw.spatial.decode_action, which records it")
    k, row, col = (int(v) for v in raw)
    if k != choice.transform_index:
        raise NotATrainingStepError(
            f"{where}: info['{TRANSFORMED_PIXEL_KEY}'] is in transform {k} but the spatial choice "
            f"says transform {choice.transform_index}")
    return k, row, col


@dataclass(frozen=True, eq=False)
class Transition:
    """One step as a learner stores it. Compare the arrays with NumPy."""

    episode_id: str
    """Episode identifier (at most :data:`EPISODE_ID_CHARS` characters)."""
    step_index: int
    """Step index within the episode, from 0."""
    rgb: np.ndarray
    """(H, W, 3) uint8 colour image of the ``before`` observation."""
    depth: np.ndarray
    """(H, W) float32 depth of the ``before`` observation, metres."""
    mask: np.ndarray
    """(H, W) bool garment mask of the ``before`` observation."""
    kind: PrimitiveKind
    """The chosen primitive."""
    transform_index: int
    """Index ``k`` of the transformed image that held the chosen pixel."""
    pixel: tuple[int, int]
    """(row, col) of the chosen pixel in transformed image ``k``, pixels."""
    reward: float
    """Weighted reward of the step (the reward's own units; ``R_CIK`` is dimensionless)."""
    reward_terms: Mapping[str, float] = field(default_factory=dict)
    """Every numeric raw reward term of the step (after, ``_before`` and ``delta_`` forms)."""
    terminated: bool = False
    """The task's success condition held after the step."""
    truncated: bool = False
    """The step limit ended the episode at this step."""
    reachable: bool = True
    """The arms followed the whole trajectory of the action."""
    intrinsics: np.ndarray = field(default_factory=lambda: np.eye(3))
    """(3, 3) pinhole intrinsics of the ``before`` camera (pixels), so that a learner can turn
    the depth into heights above the table (:class:`garmentfw.types.CameraModel`)."""
    world_from_camera: np.ndarray = field(default_factory=lambda: np.eye(4))
    """(4, 4) pose of the ``before`` camera in the world, metres."""
    target_mask: np.ndarray | None = None
    """(H, W) bool mask of the garment's goal pose in the ``before`` image
    (:attr:`garmentfw.types.GarmentTarget.mask`); None where unknown (a LeRobot dataset, a
    real robot without a goal)."""

    def __post_init__(self) -> None:
        rgb = np.ascontiguousarray(self.rgb, dtype=np.uint8)
        depth = np.ascontiguousarray(self.depth, dtype=np.float32)
        mask = np.ascontiguousarray(self.mask, dtype=bool)
        if rgb.ndim != 3 or rgb.shape[2] != 3 or depth.shape != rgb.shape[:2] or mask.shape != rgb.shape[:2]:
            raise ValueError(f"rgb (H, W, 3), depth (H, W) and mask (H, W) must agree, got "
                             f"{rgb.shape}, {depth.shape}, {mask.shape}")
        if len(self.episode_id) > EPISODE_ID_CHARS:
            raise ValueError(f"episode id {self.episode_id!r} is longer than {EPISODE_ID_CHARS} characters")
        intrinsics = np.asarray(self.intrinsics, dtype=np.float64).reshape(3, 3)
        pose = np.asarray(self.world_from_camera, dtype=np.float64).reshape(4, 4)
        for name, value in (("rgb", rgb), ("depth", depth), ("mask", mask),
                            ("intrinsics", intrinsics), ("world_from_camera", pose)):
            object.__setattr__(self, name, value)
        if self.target_mask is not None:
            target = np.ascontiguousarray(self.target_mask, dtype=bool)
            if target.shape != mask.shape:
                raise ValueError(f"target_mask {target.shape} must match the mask {mask.shape}")
            object.__setattr__(self, "target_mask", target)
        object.__setattr__(self, "kind", PrimitiveKind(self.kind))
        object.__setattr__(self, "step_index", int(self.step_index))
        object.__setattr__(self, "transform_index", int(self.transform_index))
        object.__setattr__(self, "pixel", (int(self.pixel[0]), int(self.pixel[1])))
        object.__setattr__(self, "reward_terms", MappingProxyType(numeric_terms(self.reward_terms)))

    @classmethod
    def from_step(cls, step: StepRecord, *,
                  choice: tuple[int, int, int] | None = None) -> Transition:
        """The transition of an episode step (its ``before`` images, choice, terms and flags).

        ``choice`` ``(k, row, col)`` replaces the action's own transformed pixel (an action
        encoded on the learner's transform set, :func:`garmentfw.spatial.encode_action`).

        Raises:
            NotATrainingStepError: No ``choice``, and the action has no spatial choice or no
                transformed pixel.

        """
        k, row, col = choice if choice is not None else _transformed_pixel(step)
        before = step.before
        return cls(
            episode_id=step.episode_id, step_index=step.index, rgb=before.rgb, depth=before.depth,
            mask=before.mask, kind=step.action.kind, transform_index=k, pixel=(row, col),
            reward=float(step.reward), reward_terms=step.reward_terms,
            terminated=bool(step.terminated), truncated=bool(step.truncated),
            reachable=bool(step.reachable), intrinsics=before.camera.intrinsics,
            world_from_camera=before.camera.world_from_camera,
            target_mask=None if before.target is None else before.target.mask,
        )

    @property
    def image_shape(self) -> tuple[int, int]:
        """(H, W) of the images, pixels."""
        return (int(self.rgb.shape[0]), int(self.rgb.shape[1]))


@dataclass(frozen=True)
class TransitionSchema:
    """The columns of a set of transitions: image size and reward-term names fix them."""

    image_shape: tuple[int, int]
    """(H, W) of the images, pixels."""
    term_names: tuple[str, ...]
    """Names of the reward terms, sorted."""
    target: bool = True
    """Hold each transition's goal mask (columns ``target_mask``, all false where the
    transition has none, and ``target_known``); False for buffers saved before they existed."""

    @classmethod
    def of(cls, transition: Transition) -> TransitionSchema:
        """The schema a transition fits."""
        return cls(transition.image_shape, tuple(transition.reward_terms))

    def columns(self) -> dict[str, tuple[tuple[int, ...], np.dtype]]:
        """Column name -> (shape of one row, dtype)."""
        h, w = self.image_shape
        columns: dict[str, tuple[tuple[int, ...], np.dtype]] = {
            "rgb": ((h, w, 3), np.dtype(np.uint8)),
            "depth": ((h, w), np.dtype(np.float32)),
            "mask": ((h, w), np.dtype(np.bool_)),
            "kind": ((), np.dtype(np.int8)),
            "transform_index": ((), np.dtype(np.int32)),
            "pixel": ((2,), np.dtype(np.int32)),
            "reward": ((), np.dtype(np.float32)),
            "terminated": ((), np.dtype(np.bool_)),
            "truncated": ((), np.dtype(np.bool_)),
            "reachable": ((), np.dtype(np.bool_)),
            "episode_id": ((), np.dtype(f"<U{EPISODE_ID_CHARS}")),
            "step_index": ((), np.dtype(np.int32)),
            "intrinsics": ((3, 3), np.dtype(np.float64)),
            "world_from_camera": ((4, 4), np.dtype(np.float64)),
        }
        if self.target:
            columns["target_mask"] = ((h, w), np.dtype(np.bool_))
            columns["target_known"] = ((), np.dtype(np.bool_))
        columns.update({TERM_PREFIX + name: ((), np.dtype(np.float32)) for name in self.term_names})
        return columns

    def row(self, transition: Transition) -> dict[str, Any]:
        """A transition's value for each column.

        Raises:
            ValueError: The transition has another image size or other reward terms.

        """
        if transition.image_shape != self.image_shape:
            raise ValueError(f"transition images are {transition.image_shape}, the buffer holds "
                             f"{self.image_shape}")
        if tuple(transition.reward_terms) != self.term_names:
            raise ValueError(f"transition reward terms {sorted(transition.reward_terms)} differ from "
                             f"the buffer's {list(self.term_names)} (one reward per buffer)")
        row: dict[str, Any] = {
            "rgb": transition.rgb, "depth": transition.depth, "mask": transition.mask,
            "kind": KINDS.index(transition.kind), "transform_index": transition.transform_index,
            "pixel": transition.pixel, "reward": transition.reward,
            "terminated": transition.terminated, "truncated": transition.truncated,
            "reachable": transition.reachable, "episode_id": transition.episode_id,
            "step_index": transition.step_index, "intrinsics": transition.intrinsics,
            "world_from_camera": transition.world_from_camera,
        }
        if self.target:
            known = transition.target_mask is not None
            row["target_mask"] = transition.target_mask if known else np.zeros(self.image_shape, bool)
            row["target_known"] = known
        row.update({TERM_PREFIX + k: v for k, v in transition.reward_terms.items()})
        return row

    def row_bytes(self) -> int:
        """Bytes one transition takes in the columns."""
        return sum(int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
                   for shape, dtype in self.columns().values())

    def to_json(self) -> dict[str, Any]:
        """JSON form."""
        return {"image_shape": list(self.image_shape), "term_names": list(self.term_names),
                "target": self.target}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> TransitionSchema:
        """Inverse of :meth:`to_json`."""
        h, w = (int(v) for v in data["image_shape"])
        return cls((h, w), tuple(str(n) for n in data["term_names"]),
                   target=bool(data.get("target", False)))


def stack_transitions(transitions: Iterable[Transition], *,
                      schema: TransitionSchema | None = None) -> Batch:
    """The columnar form of transitions (the schema of the first one by default).

    Raises:
        ValueError: No transitions, or one that does not fit the schema.

    """
    items: Sequence[Transition] = list(transitions)
    if not items:
        raise ValueError("stack_transitions needs at least one transition")
    schema = schema or TransitionSchema.of(items[0])
    rows = [schema.row(t) for t in items]
    return {name: np.asarray([r[name] for r in rows], dtype=dtype).reshape(len(rows), *shape)
            for name, (shape, dtype) in schema.columns().items()}
