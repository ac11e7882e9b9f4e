"""Reading episode files back: core records from a checked scan of the MCAP records.

:func:`scan` (from :mod:`garmentfw.record.integrity`) reads a file record by record and says
precisely what is wrong with a bad one; :func:`read_episode` and :func:`iter_episodes` rebuild
:class:`garmentfw.types.StepRecord`s (what the export and offline training use).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from garmentfw.errors import RecordingError
from garmentfw.garments.build import parse_category
from garmentfw.keys import METADATA_CONFIG, METADATA_EPISODE, METADATA_VERSIONS, TOPIC
from garmentfw.record import messages as msg
from garmentfw.record.integrity import Scan, scan
from garmentfw.types import (
    ArmBase,
    CameraModel,
    Difficulty,
    EpisodeMeta,
    Frame,
    GarmentSpec,
    GarmentTarget,
    Observation,
    PrimitiveAction,
    PrimitiveKind,
    PrivilegedState,
    SpatialChoice,
    Split,
    StepRecord,
    TaskSpec,
    crumple_from_mapping,
)

__all__ = ["Episode", "Scan", "episode_files", "iter_episodes", "read_episode", "scan"]


@dataclass(frozen=True)
class Episode:
    """One recorded episode: its metadata and steps, in order."""

    path: Path
    meta: EpisodeMeta
    steps: tuple[StepRecord, ...]
    complete: bool
    """False for a truncated file read with ``allow_incomplete`` (its open step is dropped)."""


def read_episode(path: Path | str, *, allow_incomplete: bool = False,
                 frames: bool = True) -> Episode:
    """The episode recorded in ``path`` as core records (observation ``target`` is not recorded).

    Args:
        path: The episode file.
        allow_incomplete: Return the complete steps of a truncated or damaged file.
        frames: Decode the dense frames (False leaves every step's ``frames`` empty; faster).

    Raises:
        RecordingError: The file is not a garmentfw episode, or is truncated/corrupt (unless
            ``allow_incomplete``: then every step before the damage is returned).

    """
    result = scan(path, allow_incomplete=allow_incomplete)
    info = result.metadata_named(METADATA_EPISODE)
    if not info:
        raise RecordingError(f"{result.path}: no '{METADATA_EPISODE}' metadata; not a garmentfw "
                             f"episode (record one with recorder=mcap)")
    meta = EpisodeMeta(
        episode_id=info["episode_id"], task=_task(json.loads(info["task"])), seed=int(info["seed"]),
        config=json.loads(result.metadata_named(METADATA_CONFIG).get("json", "{}")),
        versions=dict(result.metadata_named(METADATA_VERSIONS)),
        git_revision=info.get("git_revision", ""),
    )
    steps = tuple(_steps(result, meta.episode_id, frames=frames))
    return Episode(path=result.path, meta=meta, steps=steps,
                   complete=not result.problem)


def episode_files(sources: Path | str | Iterable[Path | str]) -> list[Path]:
    """Episode files of a run directory (``episodes/*.mcap``), a folder of ``.mcap``, or files."""
    items = [sources] if isinstance(sources, str | Path) else list(sources)
    files: list[Path] = []
    for item in map(Path, items):
        if item.is_dir():
            folder = item / "episodes" if (item / "episodes").is_dir() else item
            found = sorted(folder.glob("*.mcap"))
            if not found:
                raise RecordingError(f"{item}: no .mcap episodes in it; pass a run directory")
            files += found
        elif item.is_file():
            files.append(item)
        else:
            raise RecordingError(f"{item}: no such file or directory")
    return files


def iter_episodes(sources: Path | str | Iterable[Path | str], *, allow_incomplete: bool = False,
                  frames: bool = True) -> Iterator[Episode]:
    """Every episode of a run directory, folder or list of files, in file-name order."""
    for path in episode_files(sources):
        yield read_episode(path, allow_incomplete=allow_incomplete, frames=frames)


# ---- rebuilding records -------------------------------------------------------------------

_STEP_VIEWS = frozenset({TOPIC.ACTION_3D, TOPIC.LOG})


def _steps(result: Scan, episode_id: str, *, frames: bool) -> Iterator[StepRecord]:
    samples: dict[int, dict[str, Any]] = {}
    actions: dict[int, dict[str, Any]] = {}
    statics: dict[int, Static] = {}
    for message in result.messages:
        topic = result.topic(message)
        if topic == TOPIC.STATIC:
            record = json.loads(message.data)
            statics[record["static"]] = _static(record)
        elif topic == TOPIC.METRICS:
            record = json.loads(message.data)
            action = actions.pop(record["step"], None)
            needed = [record["before"], record["after"], *record["frames"]]
            if action is None or any(s not in samples for s in needed):
                continue  # a step whose messages were lost: skip it rather than guess
            dense = tuple(_frame(samples[s]) for s in record["frames"]) if frames else ()
            yield StepRecord(
                episode_id=record.get("episode_id", episode_id), index=record["step"],
                before=_observation(samples[record["before"]], statics), action=_action(action),
                after=_observation(samples[record["after"]], statics),
                metrics=_floats(record["metrics"]), reward_terms=_floats(record["reward_terms"]),
                reward=_float(record["reward"]), **_ending(record), frames=dense,
                wall_time_s=_float(record["wall_time_s"]),
            )
            for s in [record["before"], *record["frames"]]:
                samples.pop(s, None)
        elif topic == TOPIC.SAMPLE:
            sample = json.loads(message.data)
            if frames or sample["kind"] != "frame":
                samples[sample["sample"]] = {"json": sample}
            else:
                samples[sample["sample"]] = {}  # known, not decoded
        elif topic == TOPIC.ACTION:
            record = json.loads(message.data)
            actions[record["step"]] = {"json": record}
        elif topic in _STEP_VIEWS:
            continue  # for Foxglove; their sequence is the step's, not a sample's
        elif topic == TOPIC.VALUE_MAP and message.sequence in actions:
            actions[message.sequence]["value_map"] = msg.decode_image(message.data)
        elif message.sequence in samples:
            samples[message.sequence][topic] = message.data


def _ending(record: Mapping[str, Any]) -> dict[str, Any]:
    """terminated, truncated, reachable and info of a ``/metrics`` record.

    Files recorded before these were written hold only ``done`` (the last step): it reads as
    truncated, never terminated, every action reachable, no info.
    """
    if "terminated" not in record:
        return {"terminated": False, "truncated": bool(record["done"]), "reachable": True,
                "info": {}}
    return {"terminated": bool(record["terminated"]), "truncated": bool(record["truncated"]),
            "reachable": bool(record["reachable"]), "info": record.get("info") or {}}


def _float(value: Any) -> float:
    return math.nan if value is None else float(value)


def _floats(values: Mapping[str, Any]) -> dict[str, float]:
    return {k: _float(v) for k, v in values.items()}


def _vectors(values: Mapping[str, list[float]]) -> dict[str, np.ndarray]:
    return {k: np.asarray(v, np.float64) for k, v in values.items()}


@dataclass(frozen=True)
class Static:
    """What a recording's observations share: target, reach maps, mesh triangles."""

    target: GarmentTarget | None = None
    reach_maps: Mapping[str, np.ndarray] = field(default_factory=dict)
    triangles: np.ndarray | None = None


def _static(record: Mapping[str, Any]) -> Static:
    t = record.get("target")
    target = None if t is None else GarmentTarget(
        mask=msg.decode_array(t["mask"]),
        particle_positions=msg.decode_array(t["particle_positions"]),
        keypoints_world={k: msg.decode_array(v) for k, v in t["keypoints_world"].items()},
        keypoints_pixel={k: msg.decode_array(v) for k, v in t["keypoints_pixel"].items()},
        flat_area_m2=float(t["flat_area_m2"]))
    triangles = record.get("triangles")
    return Static(target=target,
                  reach_maps={k: msg.decode_array(v) for k, v in record.get("reach_maps", {}).items()},
                  triangles=None if triangles is None else msg.decode_array(triangles))


def _poses(info: Mapping[str, Any]) -> dict[str, np.ndarray]:
    return {k: msg.decode_array(v) for k, v in info.get("link_poses", {}).items()}


def _observation(sample: Mapping[str, Any], statics: Mapping[int, Static]) -> Observation:
    info = sample["json"]
    static = statics.get(info.get("static", -1), Static())  # files before the static record: none
    cam = info["camera"]
    camera = CameraModel(width=int(cam["width"]), height=int(cam["height"]),
                         intrinsics=np.asarray(cam["intrinsics"], np.float64),
                         world_from_camera=np.asarray(cam["world_from_camera"], np.float64))
    state = None
    if info["has_state"]:
        if TOPIC.PARTICLES in sample:
            points, velocities = msg.decode_points(sample[TOPIC.PARTICLES])
        else:
            points, velocities = np.zeros((0, 3), np.float32), None
        state = PrivilegedState(particle_positions=points, keypoints=_vectors(info["keypoints"]),
                                particle_velocities=velocities, triangles=static.triangles)
    return Observation(
        rgb=msg.decode_image(sample[TOPIC.RGB]),
        depth=msg.decode_image(sample[TOPIC.DEPTH]),
        mask=msg.decode_image(sample[TOPIC.MASK]) > 127,
        camera=camera, state=state, joint_positions=_vectors(info["joint_positions"]),
        link_poses=_poses(info), sim_time_s=float(info["sim_time_s"]), target=static.target,
        reach_maps=static.reach_maps, arms=tuple(_arm(a) for a in info.get("arms", ())),
    )


def _frame(sample: Mapping[str, Any]) -> Frame:
    info = sample["json"]
    points = (msg.decode_points(sample[TOPIC.PARTICLES])[0] if TOPIC.PARTICLES in sample
              else np.zeros((0, 3), np.float32))
    return Frame(
        sim_time_s=float(info["sim_time_s"]), particle_positions=points,
        gripper_positions=_vectors(info["gripper_positions"]),
        joint_positions=_vectors(info["joint_positions"]), link_poses=_poses(info),
        rgb=msg.decode_image(sample[TOPIC.RGB]) if TOPIC.RGB in sample else None,
    )


def _arm(value: Mapping[str, Any]) -> ArmBase:
    x, y, z = (float(v) for v in value["position_m"])
    return ArmBase(name=str(value["name"]), position_m=(x, y, z), yaw_rad=float(value["yaw_rad"]),
                   reach_m=float(value["reach_m"]), robot=str(value.get("robot", "")))


def _optional_array(value: Any) -> np.ndarray | None:
    return None if value is None else np.asarray(value, np.float64)


def _action(entry: Mapping[str, Any]) -> PrimitiveAction:
    a = entry["json"]
    return PrimitiveAction(
        kind=PrimitiveKind(a["primitive"]), picks_world=np.asarray(a["picks_world"], np.float64),
        places_world=_optional_array(a["places_world"]),
        picks_pixel=_optional_array(a["picks_pixel"]),
        places_pixel=_optional_array(a["places_pixel"]), arms=tuple(a["arms"]),
        grasp_keypoints=tuple(a.get("grasp_keypoints", ())),
        choice=_choice(a, entry.get("value_map")), info=a.get("info") or {},
    )


def _choice(action: Mapping[str, Any], value_map: np.ndarray | None) -> SpatialChoice | None:
    """The spatial choice of a ``/policy/action`` record, with its ``/policy/value_map``.

    Files recorded before :class:`~garmentfw.types.SpatialChoice` existed hold its fields flat
    in the action; they read as a choice when the transform index, rotation and scale were set
    (spatial decoding always set the three together), else as none.
    """
    c = action.get("choice", action)
    if c is None or any(c.get(key) is None for key in ("transform_index", "rotation_rad", "scale")):
        return None
    return SpatialChoice(transform_index=c["transform_index"], rotation_rad=c["rotation_rad"],
                         scale=c["scale"], value=c.get("value"), value_map=value_map)


def _task(data: Mapping[str, Any]) -> TaskSpec:
    """The task of a recording's JSON (:func:`garmentfw.record.sink.task_to_json`).

    Split and difficulty are stored as their values and the crumpling as a flat mapping, read
    back into :data:`garmentfw.types.Crumple` records by the task's difficulty.
    """
    garment = dict(data["garment"])
    garment["category"] = parse_category(str(garment["category"]))
    garment["split"] = Split(garment.get("split", Split.TRAIN))
    difficulty = Difficulty(data.get("difficulty", Difficulty.HARD))
    return TaskSpec(
        task_id=data["task_id"], seed=int(data["seed"]), garment=GarmentSpec(**garment),
        difficulty=difficulty, mass_kg=float(data.get("mass_kg", 0.5)),
        stiffness=float(data.get("stiffness", 0.9)),
        crumple=crumple_from_mapping(difficulty, data.get("crumple") or {}),
    )
