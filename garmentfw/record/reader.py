"""Reading episode files back: a checked scan of the MCAP records, and core records from it.

:func:`scan` reads a file record by record and says precisely what is wrong with a bad one;
:func:`read_episode` and :func:`iter_episodes` rebuild :class:`garmentfw.types.StepRecord`s
(what the export and offline training use).
"""

from __future__ import annotations

import io
import json
import math
import struct
import zlib
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Header, Message, Metadata, Schema
from mcap.stream_reader import CRCValidationError, StreamReader

from garmentfw.errors import RecordingError
from garmentfw.keys import METADATA_CONFIG, METADATA_EPISODE, METADATA_VERSIONS, TOPIC
from garmentfw.record import messages as msg
from garmentfw.types import (
    CameraModel,
    EpisodeMeta,
    Frame,
    GarmentCategory,
    GarmentSpec,
    Observation,
    PrimitiveAction,
    PrimitiveKind,
    PrivilegedState,
    StepRecord,
    TaskSpec,
)

__all__ = ["Episode", "Scan", "episode_files", "iter_episodes", "read_episode", "scan"]

_MAGIC = b"\x89MCAP0\r\n"
_RECOVER_HINT = "keep its complete steps with `garmentfw inspect --recover IN OUT`"


@dataclass
class Scan:
    """Everything a sequential read of one MCAP file found."""

    path: Path
    header: Header | None = None
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: list[Metadata] = field(default_factory=list)
    chunks: int = 0
    complete: bool = False
    """True when the file ends with a footer (the writer finished it)."""
    problem: str = ""
    """Why the read stopped early (truncated or corrupt), empty for a complete file."""

    def topic(self, message: Message) -> str:
        """Topic of a message."""
        return self.channels[message.channel_id].topic

    def metadata_named(self, name: str) -> Mapping[str, str]:
        """The metadata record ``name`` (empty when missing)."""
        return next((m.metadata for m in self.metadata if m.name == name), {})


def scan(path: Path | str, *, allow_incomplete: bool = False) -> Scan:
    """Read every record of ``path`` in file order, validating chunk CRCs.

    Args:
        path: The MCAP file.
        allow_incomplete: Return what was read before a truncation or corruption (every complete
            chunk) instead of raising.

    Raises:
        RecordingError: Not a file, not MCAP, or (unless ``allow_incomplete``) truncated/corrupt.

    """
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"{path}: no such file; pass an episode .mcap file or a run directory")
    with path.open("rb") as stream:
        if stream.read(len(_MAGIC)) != _MAGIC:
            raise RecordingError(f"{path}: not an MCAP file (bad magic bytes); pass a .mcap episode")
        stream.seek(0)
        result = Scan(path=path)
        offset = 0
        try:
            for record in StreamReader(stream, emit_chunks=True, validate_crcs=True).records:
                offset = stream.tell()
                if isinstance(record, Chunk):
                    _add_chunk(result, record)
                else:
                    _add_record(result, record)
                if isinstance(record, Footer):
                    result.complete = True
        except CRCValidationError:
            result.problem = f"corrupt: CRC mismatch in the record at byte {offset}"
        except (McapError, struct.error, EOFError, ValueError, zlib.error) as error:
            size = path.stat().st_size
            if _is_truncation(error):
                result.problem = f"truncated: the record at byte {offset} of {size} is incomplete"
            else:
                result.problem = f"corrupt: the record at byte {offset} is unreadable ({error})"
        except Exception as error:  # zstd/lz4 raise their own types
            result.problem = f"corrupt: the record at byte {offset} is unreadable ({error})"
    if not result.complete and not result.problem:
        result.problem = "truncated (no footer)"
    if result.problem and not allow_incomplete:
        raise RecordingError(f"{path}: {result.problem}, {result.chunks} complete chunks; "
                             f"{_RECOVER_HINT}")
    return result


def _is_truncation(error: Exception) -> bool:
    return type(error).__name__ == "EndOfFile" or isinstance(error, EOFError | struct.error)


def _add_chunk(result: Scan, chunk: Chunk) -> None:
    for record in _chunk_records(chunk):  # parsed whole before any is used: all or nothing
        _add_record(result, record)
    result.chunks += 1


_MESSAGE_HEAD = struct.Struct("<HIQQ")
_OPCODE_LENGTH = struct.Struct("<BQ")


def _chunk_records(chunk: Chunk) -> list[Any]:
    """The records of a chunk, CRC-checked (a faster equivalent of mcap's ``breakup_chunk``)."""
    if chunk.compression == "zstd":
        import zstandard

        data = zstandard.decompress(chunk.data, chunk.uncompressed_size)
    elif chunk.compression == "lz4":
        import lz4.frame

        data = lz4.frame.decompress(chunk.data)
    elif chunk.compression == "":
        data = chunk.data
    else:
        raise ValueError(f"unknown chunk compression {chunk.compression!r}")
    if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        raise CRCValidationError(expected=chunk.uncompressed_crc, actual=zlib.crc32(data),
                                 record=chunk)
    records: list[Any] = []
    position, size = 0, len(data)
    while position < size:
        opcode, length = _OPCODE_LENGTH.unpack_from(data, position)
        start, end = position + 9, position + 9 + length
        if end > size:
            raise ValueError("a record overruns its chunk")
        if opcode == Opcode.MESSAGE:
            channel_id, sequence, log_time, publish_time = _MESSAGE_HEAD.unpack_from(data, start)
            records.append(Message(channel_id=channel_id, sequence=sequence, log_time=log_time,
                                   publish_time=publish_time, data=data[start + 22:end]))
        elif opcode in (Opcode.SCHEMA, Opcode.CHANNEL):
            kind = Schema if opcode == Opcode.SCHEMA else Channel
            records.append(kind.read(ReadDataStream(io.BytesIO(data[start:end]))))
        position = end
    return records


def _add_record(result: Scan, record: Any) -> None:
    if isinstance(record, Header):
        result.header = record
    elif isinstance(record, Schema):
        result.schemas[record.id] = record
    elif isinstance(record, Channel):
        result.channels[record.id] = record
    elif isinstance(record, Message):
        if record.channel_id in result.channels:
            result.messages.append(record)
    elif isinstance(record, Metadata) and all(m.name != record.name for m in result.metadata):
        result.metadata.append(record)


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

def _steps(result: Scan, episode_id: str, *, frames: bool) -> Iterator[StepRecord]:
    samples: dict[int, dict[str, Any]] = {}
    actions: dict[int, dict[str, Any]] = {}
    for message in result.messages:
        topic = result.topic(message)
        if topic == TOPIC.METRICS:
            record = json.loads(message.data)
            action = actions.pop(record["step"], None)
            needed = [record["before"], record["after"], *record["frames"]]
            if action is None or any(s not in samples for s in needed):
                continue  # a step whose messages were lost: skip it rather than guess
            dense = tuple(_frame(samples[s]) for s in record["frames"]) if frames else ()
            yield StepRecord(
                episode_id=record.get("episode_id", episode_id), index=record["step"],
                before=_observation(samples[record["before"]]), action=_action(action),
                after=_observation(samples[record["after"]]),
                metrics=_floats(record["metrics"]), reward_terms=_floats(record["reward_terms"]),
                reward=_float(record["reward"]), done=bool(record["done"]), frames=dense,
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
        elif topic == TOPIC.VALUE_MAP and message.sequence in actions:
            actions[message.sequence]["value_map"] = msg.decode_image(message.data)
        elif message.sequence in samples:
            samples[message.sequence][topic] = message.data


def _float(value: Any) -> float:
    return math.nan if value is None else float(value)


def _floats(values: Mapping[str, Any]) -> dict[str, float]:
    return {k: _float(v) for k, v in values.items()}


def _vectors(values: Mapping[str, list[float]]) -> dict[str, np.ndarray]:
    return {k: np.asarray(v, np.float64) for k, v in values.items()}


def _observation(sample: Mapping[str, Any]) -> Observation:
    info = sample["json"]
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
                                particle_velocities=velocities)
    return Observation(
        rgb=msg.decode_image(sample[TOPIC.RGB]),
        depth=msg.decode_image(sample[TOPIC.DEPTH]),
        mask=msg.decode_image(sample[TOPIC.MASK]) > 127,
        camera=camera, state=state, joint_positions=_vectors(info["joint_positions"]),
        sim_time_s=float(info["sim_time_s"]),
    )


def _frame(sample: Mapping[str, Any]) -> Frame:
    info = sample["json"]
    points = (msg.decode_points(sample[TOPIC.PARTICLES])[0] if TOPIC.PARTICLES in sample
              else np.zeros((0, 3), np.float32))
    return Frame(
        sim_time_s=float(info["sim_time_s"]), particle_positions=points,
        gripper_positions=_vectors(info["gripper_positions"]),
        joint_positions=_vectors(info["joint_positions"]),
        rgb=msg.decode_image(sample[TOPIC.RGB]) if TOPIC.RGB in sample else None,
    )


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
        rotation_rad=a["rotation_rad"], scale=a["scale"], transform_index=a["transform_index"],
        value=a["value"], value_map=entry.get("value_map"), info=a.get("info") or {},
    )


def _task(data: Mapping[str, Any]) -> TaskSpec:
    garment = dict(data["garment"])
    garment["category"] = GarmentCategory(garment["category"])
    return TaskSpec(
        task_id=data["task_id"], seed=int(data["seed"]), garment=GarmentSpec(**garment),
        difficulty=data.get("difficulty", "hard"), mass_kg=float(data.get("mass_kg", 0.5)),
        stiffness=float(data.get("stiffness", 0.9)), crumple=dict(data.get("crumple", {})),
    )
