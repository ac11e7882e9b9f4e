"""Offline data from a LeRobot v3 dataset exported by garmentfw (``garmentfw export lerobot``).

The dataset is read with lerobot's own :class:`LeRobotDataset`, offline. Each decision frame
(``observation.decision``) becomes a :class:`Transition`: its image, depth, mask and camera, the
action rebuilt from the ``action`` vector and encoded onto the learner's transform set
(:func:`garmentfw.spatial.encode_action`; a dataset carries no transform index), and the outcome
(``next.*``) of the primitive's last frame, which with ``--dense`` is its last dense frame.
lerobot imports torch, so it is imported inside functions only.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from garmentfw.errors import ConfigError
from garmentfw.keys import (
    ACTION,
    ACTION_NAMES,
    ARM_CODES,
    DECISION,
    NEXT_REACHABLE,
    NEXT_REWARD,
    NEXT_REWARD_TERMS,
    NEXT_TERMINATED,
    NEXT_TRUNCATED,
    OBS_CAMERA_INTRINSICS,
    OBS_CAMERA_POSE,
    OBS_DEPTH,
    OBS_IMAGE_TOP,
    OBS_MASK,
    PRIMITIVE_CODES,
)
from garmentfw.learning.offline import OfflineData
from garmentfw.learning.transitions import Transition
from garmentfw.types import CameraModel, PrimitiveAction, PrimitiveKind

if TYPE_CHECKING:
    from garmentfw.spatial import TransformSet

__all__ = ["is_lerobot_dataset", "lerobot_transitions"]

_REPO_ID = "garmentfw/local"
"""``repo_id`` given to lerobot: ``meta/info.json`` holds none, and with ``root`` given lerobot
reads that folder and uses the id only as a label."""
_NEEDED = (OBS_MASK, OBS_CAMERA_INTRINSICS, OBS_CAMERA_POSE, DECISION, NEXT_REWARD_TERMS)
"""Features a learner needs that exports before them lack."""
_COLUMNS = ("episode_index", DECISION, ACTION, OBS_CAMERA_INTRINSICS, OBS_CAMERA_POSE,
            NEXT_REWARD, NEXT_REWARD_TERMS, NEXT_TERMINATED, NEXT_TRUNCATED, NEXT_REACHABLE)
"""Columns read for every frame; images are decoded for the kept decision frames only."""
_SPATIAL = (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
_KIND_OF_CODE = {code: PrimitiveKind(kind) for kind, code in PRIMITIVE_CODES.items()}
_ARM_OF_CODE = {code: arm for arm, code in ARM_CODES.items()}


@dataclass(frozen=True)
class _Primitive:
    """Where one primitive's frames lie in the dataset."""

    decision: int
    """Dataset index of its decision frame."""
    last: int
    """Dataset index of its last frame (the decision frame itself without dense frames)."""
    episode: int
    """``episode_index``."""
    step: int
    """Position of the decision within its episode, from 0."""


def is_lerobot_dataset(path: Path | str) -> bool:
    """``path`` is a folder holding ``meta/info.json`` (a LeRobot dataset's root)."""
    return (Path(path) / "meta" / "info.json").is_file()


def _features(root: Path) -> dict[str, Any]:
    """The ``features`` of ``meta/info.json``, checked for what a learner needs."""
    if not is_lerobot_dataset(root):
        raise ConfigError(f"{root} is not a LeRobot dataset (no meta/info.json); give the "
                          f"dataset's root, OUT_ROOT/user/name of `garmentfw export lerobot`")
    try:
        features = dict(json.loads((root / "meta" / "info.json").read_text())["features"])
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise ConfigError(f"{root}/meta/info.json cannot be read ({error}); export the dataset "
                          f"again with `garmentfw export lerobot`") from None
    missing = [key for key in _NEEDED if key not in features]
    if missing:
        raise ConfigError(f"{root} was exported without {'/'.join(missing)}; export it again "
                          f"with `garmentfw export lerobot`")
    return features


_AGAIN = "copy it again whole, or export it again with `garmentfw export lerobot`"


def _check_files(root: Path) -> None:
    """Every file the dataset's metadata names is there (lerobot would go to the Hub for it).

    Raises:
        ConfigError: In one line, naming the first missing or unreadable file.

    """
    import pyarrow.parquet as pq

    info = json.loads((root / "meta" / "info.json").read_text())
    tasks, episodes = root / "meta" / "tasks.parquet", sorted((root / "meta" / "episodes").rglob("*.parquet"))
    for path in (tasks, *([] if episodes else [root / "meta" / "episodes" / "chunk-000" / "file-000.parquet"])):
        if not path.is_file():
            raise ConfigError(f"the LeRobot dataset {root} lacks {path.relative_to(root)}; {_AGAIN}")
    keys = {"data": info.get("data_path")}
    keys.update({f"videos/{name}": info.get("video_path") for name, feature in info["features"].items()
                 if feature.get("dtype") == "video"})
    for part in episodes:
        try:
            table = pq.read_table(part).to_pydict()
        except (OSError, ValueError) as error:
            raise ConfigError(f"the LeRobot dataset {root} has an unreadable "
                              f"{part.relative_to(root)} ({error}); {_AGAIN}") from None
        for prefix, template in keys.items():
            if not template or f"{prefix}/chunk_index" not in table:
                continue
            video_key = prefix.removeprefix("videos/")
            for chunk, file in zip(table[f"{prefix}/chunk_index"], table[f"{prefix}/file_index"],
                                   strict=True):
                path = root / template.format(chunk_index=chunk, file_index=file, video_key=video_key)
                if not path.is_file():
                    raise ConfigError(f"the LeRobot dataset {root} lacks "
                                      f"{path.relative_to(root)}, which its episodes name; {_AGAIN}")


def _open(root: Path) -> Any:
    """The dataset opened with lerobot's ``LeRobotDataset``: offline, depth in metres.

    Raises:
        ConfigError: In one line, when a file is missing or lerobot cannot read the dataset.

    """
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    _check_files(root)
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    try:
        return LeRobotDataset(_REPO_ID, root=root, depth_output_unit="m", video_backend="pyav")
    except Exception as error:  # lerobot, datasets and pyarrow raise many kinds
        first = (str(error).strip().splitlines() or [type(error).__name__])[0]
        raise ConfigError(f"the LeRobot dataset {root} cannot be read ({type(error).__name__}: "
                          f"{first[:200]}); {_AGAIN}") from None


def _columns(dataset: Any) -> dict[str, np.ndarray]:
    """Every frame's non-image columns, as NumPy arrays with a leading frame axis."""
    table = dataset.hf_dataset.select_columns(list(_COLUMNS)).with_format("numpy")[:]
    return {key: np.asarray(table[key]) for key in _COLUMNS}


def _primitives(episode_index: np.ndarray, decision: np.ndarray) -> list[_Primitive]:
    """The primitives of the dataset: a decision frame and the dense frames that follow it."""
    episode_index, decision = episode_index.ravel(), decision.ravel().astype(bool)
    starts = np.flatnonzero(decision)
    found, step = [], 0
    for n, start in enumerate(starts):
        episode = int(episode_index[start])
        if n > 0 and int(episode_index[starts[n - 1]]) != episode:
            step = 0
        end = int(starts[n + 1]) if n + 1 < len(starts) else len(decision)
        same = np.flatnonzero(episode_index[start:end] == episode)
        found.append(_Primitive(int(start), int(start + same[-1]), episode, step))
        step += 1
    return found


def _pixels(v: Mapping[str, float], what: str, count: int) -> np.ndarray | None:
    """(count, 2) pixels of the picks or places, or None when one is unknown (-1)."""
    pixels = np.array([[v[f"{what}_{i}.row_px"], v[f"{what}_{i}.col_px"]] for i in range(count)],
                      np.float64).reshape(count, 2)
    return None if (pixels < 0).any() else pixels


def _points(v: Mapping[str, float], what: str, count: int) -> np.ndarray:
    """(count, 3) world points of the picks or places, metres."""
    return np.array([[v[f"{what}_{i}.{axis}"] for axis in ("x_m", "y_m", "z_m")]
                     for i in range(count)], np.float64).reshape(count, 3)


def _action(vector: np.ndarray) -> PrimitiveAction:
    """The :class:`PrimitiveAction` of an ``action`` vector (layout :data:`ACTION_NAMES`).

    Raises:
        ConfigError: An unknown primitive code.

    """
    v = dict(zip(ACTION_NAMES, np.asarray(vector, np.float64).tolist(), strict=True))
    code = round(v["primitive"])
    if code not in _KIND_OF_CODE:
        raise ConfigError(f"action vector with primitive code {code}; known codes are "
                          f"{PRIMITIVE_CODES}")
    kind, count = _KIND_OF_CODE[code], round(v["num_grasps"])
    fling = kind is PrimitiveKind.FLING
    arms = tuple(_ARM_OF_CODE.get(round(v[f"arm_{i}"]), "") for i in range(count))
    return PrimitiveAction(
        kind=kind, picks_world=_points(v, "pick", count),
        places_world=None if fling else _points(v, "place", count),
        picks_pixel=_pixels(v, "pick", count),
        places_pixel=None if fling else _pixels(v, "place", count),
        arms=arms if all(arms) else (),
    )


def _camera(columns: Mapping[str, np.ndarray], index: int, shape: Sequence[int]) -> CameraModel:
    """The camera of frame ``index``; ``shape`` the image feature's (H, W, 3)."""
    return CameraModel(
        width=int(shape[1]), height=int(shape[0]),
        intrinsics=columns[OBS_CAMERA_INTRINSICS][index].astype(np.float64).reshape(3, 3),
        world_from_camera=columns[OBS_CAMERA_POSE][index].astype(np.float64).reshape(4, 4))


def _rgb(image: Any) -> np.ndarray:
    """(H, W, 3) uint8 of lerobot's (3, H, W) float image in [0, 1] (exact for PNG images)."""
    chw = image.numpy()
    if chw.dtype != np.uint8:
        chw = np.rint(chw * 255.0).clip(0, 255).astype(np.uint8)
    return np.ascontiguousarray(chw.transpose(1, 2, 0))


def _terms(names: Sequence[str], values: np.ndarray) -> dict[str, float]:
    """Term name -> value of a ``next.reward_terms`` vector (``["none"]``: no terms)."""
    if list(names) == ["none"]:
        return {}
    return {str(name): float(value) for name, value in zip(names, values.ravel(), strict=True)}


def _transition(item: Mapping[str, Any], columns: Mapping[str, np.ndarray], primitive: _Primitive,
                kind: PrimitiveKind, choice: tuple[int, int, int],
                term_names: Sequence[str]) -> Transition:
    """The transition of a primitive: its decision frame's item, its last frame's outcome."""
    last, (k, row, col) = primitive.last, choice
    return Transition(
        episode_id=f"lerobot_{primitive.episode:06d}", step_index=primitive.step,
        rgb=_rgb(item[OBS_IMAGE_TOP]), depth=item[OBS_DEPTH].numpy()[0],
        mask=item[OBS_MASK].numpy()[0] > 0.5, kind=kind, transform_index=k, pixel=(row, col),
        reward=float(columns[NEXT_REWARD][last]),
        reward_terms=_terms(term_names, columns[NEXT_REWARD_TERMS][last]),
        terminated=bool(columns[NEXT_TERMINATED][last]),
        truncated=bool(columns[NEXT_TRUNCATED][last]),
        reachable=bool(columns[NEXT_REACHABLE][last]),
        intrinsics=columns[OBS_CAMERA_INTRINSICS][primitive.decision].reshape(3, 3),
        world_from_camera=columns[OBS_CAMERA_POSE][primitive.decision].reshape(4, 4),
    )


def _check_size(root: Path, shape: Sequence[int], transforms: TransformSet) -> None:
    if (int(shape[0]), int(shape[1])) != tuple(transforms.image_size):
        raise ConfigError(f"{root} holds {shape[0]}x{shape[1]} images, the transform set "
                          f"{transforms.name!r} {transforms.image_size[0]}x"
                          f"{transforms.image_size[1]}; build the transform set with "
                          f"image_size=({shape[0]}, {shape[1]})")


def lerobot_transitions(root: Path | str, transforms: TransformSet | None, *,
                        max_error_px: float) -> OfflineData:
    """Every usable decision frame of the LeRobot dataset at ``root`` as a transition.

    Args:
        root: The dataset's root (``OUT_ROOT/user/name`` of ``garmentfw export lerobot``).
        transforms: The learner's transform set; every action is encoded onto it.
        max_error_px: Largest distance, observation pixels, between an encoded action's points
            and the recorded ones.

    Returns:
        The transitions and the counts of what was left out.

    Raises:
        ConfigError: In one line: ``transforms`` is None, ``root`` is not a dataset, it was
            exported before the features a learner needs, or its images differ in size from
            the transform set's.

    """
    from garmentfw.spatial import encode_action

    root = Path(root)
    if transforms is None:
        raise ConfigError(f"{root}: a LeRobot dataset carries no transform index; give the "
                          f"learner's transform set to encode its actions onto")
    features = _features(root)
    shape = features[OBS_IMAGE_TOP]["shape"]
    _check_size(root, shape, transforms)
    term_names = features[NEXT_REWARD_TERMS]["names"]
    dataset = _open(root)
    columns = _columns(dataset)
    kept: list[Transition] = []
    too_far = not_spatial = 0
    for primitive in _primitives(columns["episode_index"], columns[DECISION]):
        action = _action(columns[ACTION][primitive.decision])
        if action.kind not in _SPATIAL:
            not_spatial += 1
            continue
        try:
            code = encode_action(transforms, action, _camera(columns, primitive.decision, shape))
        except ValueError:  # e.g. a pick-and-place of two grasps: not on the action maps
            not_spatial += 1
            continue
        if code.error_px > max_error_px:
            too_far += 1
            continue
        kept.append(_transition(dataset[primitive.decision], columns, primitive, action.kind,
                                (code.transform_index, *code.pixel), term_names))
    return OfflineData(tuple(kept), int(dataset.meta.total_episodes), len(kept), too_far,
                       not_spatial)
