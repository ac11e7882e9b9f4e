"""The MCAP episode recorder: one Foxglove-ready ``<episode_id>.mcap`` file per episode.

Crash safety: every step ends its chunk and flushes the file, so a killed process loses at most the
chunk that was open (the step in progress). ``garmentfw inspect --recover`` rewrites the rest into
a valid file. ``log_time`` is the simulated time in integer nanoseconds, never decreasing.
"""

from __future__ import annotations

import contextlib
import dataclasses
import errno
import json
import os
import re
import shutil
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np
from mcap.writer import CompressionType, Writer
from mcap_protobuf.schema import build_file_descriptor_set

import garmentfw
from garmentfw.camera import world_to_pixel
from garmentfw.errors import RecordingError
from garmentfw.keys import (
    METADATA_CONFIG,
    METADATA_EPISODE,
    METADATA_VERSIONS,
    RECORDING_PROFILE,
    SCHEMA,
    TOPIC,
)
from garmentfw.record import messages as msg
from garmentfw.record.config import McapSinkConfig
from garmentfw.types import (
    EpisodeMeta,
    Frame,
    Observation,
    PrimitiveAction,
    SpatialChoice,
    StepRecord,
    TaskSpec,
    crumple_to_mapping,
)

__all__ = ["McapSink", "episode_filename", "task_to_json", "write_error"]

# topic -> schema name; protobuf schemas carry their FileDescriptorSet, JSON ones a JSON schema
_CHANNELS = {
    TOPIC.SAMPLE: SCHEMA.SAMPLE,
    TOPIC.STATIC: SCHEMA.STATIC,
    TOPIC.RGB: SCHEMA.RAW_IMAGE,
    TOPIC.DEPTH: SCHEMA.RAW_IMAGE,
    TOPIC.MASK: SCHEMA.RAW_IMAGE,
    TOPIC.CALIBRATION: SCHEMA.CAMERA_CALIBRATION,
    TOPIC.PARTICLES: SCHEMA.POINT_CLOUD,
    TOPIC.TF: SCHEMA.FRAME_TRANSFORMS,
    TOPIC.MESH: SCHEMA.SCENE_UPDATE,
    TOPIC.JOINT_STATES: SCHEMA.JOINT_STATES,
    TOPIC.PICKERS: SCHEMA.SCENE_UPDATE,
    TOPIC.KEYPOINTS: SCHEMA.IMAGE_ANNOTATIONS,
    TOPIC.KEYPOINTS_3D: SCHEMA.SCENE_UPDATE,
    TOPIC.ACTION: SCHEMA.ACTION,
    TOPIC.ACTION_3D: SCHEMA.SCENE_UPDATE,
    TOPIC.LOG: SCHEMA.LOG,
    TOPIC.VALUE_MAP: SCHEMA.RAW_IMAGE,
    TOPIC.METRICS: SCHEMA.METRICS,
}
_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
                "none": CompressionType.NONE}


def episode_filename(episode_id: str) -> str:
    """File name of an episode: its id with anything but ``[A-Za-z0-9._-]`` replaced by ``_``."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", episode_id) + ".mcap"


def task_to_json(task: TaskSpec) -> str:
    """JSON of a task without its cached particle positions.

    Enums are written as their values and the crumple record in its stored form
    (:func:`garmentfw.types.crumple_to_mapping`): the JSON of recordings made before the typed
    records, which :mod:`garmentfw.record.reader` reads back into them.
    """
    fields = {f.name: getattr(task, f.name) for f in dataclasses.fields(task)
              if f.name != "initial_positions"}
    fields["garment"] = dataclasses.asdict(task.garment)
    fields["garment"]["category"] = str(task.garment.category)
    fields["garment"]["split"] = str(task.garment.split)
    fields["difficulty"] = str(task.difficulty)
    fields["crumple"] = crumple_to_mapping(task.crumple)
    return msg.dumps(fields).decode()


_FULL = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)
"""Errors of a full disk, a full quota and a file-size limit."""


def write_error(path: Path | None, error: OSError) -> str:
    """One line for a failed write of the episode file ``path``: what, where, how much space.

    A full disk names the free space there and the size of the largest episode already in the
    folder (what each episode still to run needs).
    """
    where = path if path is not None else Path(".")
    if error.errno not in _FULL:
        return f"cannot write {where}: {error.strerror or error}"
    folder = where.parent
    try:
        free = shutil.disk_usage(folder).free
        sizes = [p.stat().st_size for p in folder.glob("*.mcap")]
    except OSError:
        free, sizes = 0, []
    episode = max(sizes, default=0)
    return (f"cannot write {where}: {error.strerror} ({free / 2**20:.2f} MiB free there; an "
            f"episode takes about {episode / 2**20:.2f} MiB): free that much per episode still to "
            "record, or write the run elsewhere with hydra.run.dir=<folder>; the episodes before "
            "it are complete")


class McapSink:
    """Implements :class:`garmentfw.core.EpisodeSink` with one MCAP file per episode."""

    def __init__(self, config: McapSinkConfig | None = None) -> None:
        self.config = config or McapSinkConfig()
        if self.config.compression not in _COMPRESSION:
            known = ", ".join(_COMPRESSION)
            raise RecordingError(f"unknown MCAP compression {self.config.compression!r}; use {known}")
        self._writer: Writer | None = None
        self._stream: IO[bytes] | None = None
        self._path: Path | None = None
        self._failed = False
        self._channels: dict[str, int] = {}
        self._frames: list[Frame] = []
        self._last_after: Observation | None = None
        self._last_sample = -1
        self._samples = 0
        self._time_ns = 0
        self._triangles: np.ndarray | None = None
        self._static: tuple[Any, ...] = ()  # the target, reach maps and triangles last written
        self._statics = -1
        self._frame_pose = self._frame_joints = b""  # what the last TF / joint states showed

    # ---- EpisodeSink -------------------------------------------------------------------

    def open(self, meta: EpisodeMeta, directory: Path) -> None:
        """Create ``directory/<episode_id>.mcap`` and write the episode's metadata records."""
        if self._writer is not None:
            self.close()
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        self._triangles = None
        self._static, self._statics = (), -1
        self._path = directory / episode_filename(meta.episode_id)
        self._failed = False
        try:
            with self._writing():
                self._open_writer(meta)
        except RecordingError:
            self.close()  # the caller has no episode to close: what was begun goes
            raise

    def _open_writer(self, meta: EpisodeMeta) -> None:
        assert self._path is not None
        self._stream = open(self._path, "wb")  # noqa: SIM115 - closed in close()
        # data CRCs cover what chunk CRCs do not (header, metadata, message indexes)
        writer = Writer(self._stream, chunk_size=self.config.chunk_size_bytes,
                        compression=_COMPRESSION[self.config.compression], enable_data_crcs=True)
        writer.start(profile=RECORDING_PROFILE, library=f"garmentfw {garmentfw.__version__}")
        schema_ids: dict[str, int] = {}
        for topic, schema in _CHANNELS.items():
            if schema not in schema_ids:
                schema_ids[schema] = _register_schema(writer, schema)
            encoding = "protobuf" if schema in msg.PROTOBUF_CLASSES else "json"
            self._channels[topic] = writer.register_channel(topic, encoding, schema_ids[schema])
        writer.add_metadata(METADATA_EPISODE, {
            "episode_id": meta.episode_id,
            "seed": str(meta.seed),
            "task_id": meta.task.task_id,
            "garment": str(meta.task.garment.category),
            "shape_id": meta.task.garment.shape_id,
            "task": task_to_json(meta.task),
            "git_revision": meta.git_revision,
        })
        writer.add_metadata(METADATA_CONFIG, {"json": msg.dumps(dict(meta.config)).decode()})
        writer.add_metadata(METADATA_VERSIONS, {str(k): str(v) for k, v in meta.versions.items()})
        self._writer = writer
        self._frames, self._last_after, self._samples, self._time_ns = [], None, 0, 0
        self._frame_pose = self._frame_joints = b""
        self._stream.flush()

    def frame(self, frame: Frame) -> None:
        """Keep a dense frame until its step arrives (at most ``dense_rate_hz`` per sim second)."""
        rate = self.config.dense_rate_hz
        if self._frames and rate > 0 and frame.sim_time_s - self._frames[-1].sim_time_s < 1.0 / rate:
            return
        self._frames.append(frame)

    def write(self, step: StepRecord) -> None:
        """Write the step's observations, action, frames and metrics; then end the chunk.

        An unreachable action is drawn red in ``/policy/action_3d`` and logged as a warning on
        ``/log``; the episode's end (terminated or truncated) is logged there too.
        """
        if self._writer is None:
            raise RecordingError("McapSink.write() before open(); open an episode first")
        with self._writing():
            self._write(step)

    def _write(self, step: StepRecord) -> None:
        assert self._writer is not None
        if step.before is not self._last_after:
            before = self._observation(step.before, step.index)
        else:
            before = self._last_sample
        self._action(step.action, step.index, before, step.before.sim_time_s,
                     reachable=step.reachable)
        self._planned_keypoints(step)
        frames = self._frames or list(_decimate(step.frames, self.config.dense_rate_hz))
        frame_ids = [self._frame(f, step.index) for f in frames]
        after = self._observation(step.after, step.index)
        if step.done:
            end = "terminated (success condition)" if step.terminated else "truncated (step limit)"
            t = self._log_time(step.after.sim_time_s)
            self._add(TOPIC.LOG, step.index, t, msg.encode_log(f"step {step.index}: episode {end}", t))
        self._json(TOPIC.METRICS, step.index, step.after.sim_time_s, {
            "episode_id": step.episode_id, "step": step.index, "before": before, "after": after,
            "frames": frame_ids, "metrics": dict(step.metrics),
            "reward_terms": dict(step.reward_terms), "reward": step.reward,
            "terminated": step.terminated, "truncated": step.truncated, "done": step.done,
            "reachable": step.reachable, "info": _plain_info(step.info),
            "wall_time_s": step.wall_time_s,
        })
        self._frames = []
        self._last_after = step.after
        self._writer.flush()  # ends the chunk and flushes the stream: the step is durable
        if self.config.fsync and self._stream is not None:
            os.fsync(self._stream.fileno())

    def close(self) -> Path | None:
        """Write the summary and indexes; returns the file (None if no episode was open).

        After a failed write (a full disk) the file is only closed: its complete steps stay
        readable (``garmentfw inspect --recover``), and None is returned.
        """
        if self._failed:
            with contextlib.suppress(OSError):
                if self._stream is not None:
                    self._stream.close()
            with contextlib.suppress(OSError):
                if self._path is not None and self._path.stat().st_size == 0:
                    self._path.unlink()  # not one byte was written: nothing to keep
            self._writer, self._stream, self._failed = None, None, False
            return None
        if self._writer is None:
            return None
        try:
            with self._writing():
                self._writer.finish()
        finally:
            if self._stream is not None:
                with contextlib.suppress(OSError):
                    self._stream.close()
            self._writer, self._stream = None, None
        return self._path

    @contextlib.contextmanager
    def _writing(self) -> Iterator[None]:
        """Turn a failed write into one line that names the file and the space it needs."""
        try:
            yield
        except OSError as error:
            self._failed = True
            raise RecordingError(write_error(self._path, error)) from None

    # ---- messages ----------------------------------------------------------------------

    def _log_time(self, sim_time_s: float) -> int:
        self._time_ns = max(self._time_ns, round(sim_time_s * 1e9))
        return self._time_ns

    def _add(self, topic: str, sequence: int, time_ns: int, data: bytes) -> None:
        assert self._writer is not None
        self._writer.add_message(self._channels[topic], log_time=time_ns, data=data,
                                 publish_time=time_ns, sequence=sequence)

    def _json(self, topic: str, sequence: int, sim_time_s: float, value: Any) -> None:
        self._add(topic, sequence, self._log_time(sim_time_s), msg.dumps(value))

    def _shared(self, obs: Observation) -> int:
        """Write the static record when the target, reach maps or triangles changed; its id."""
        triangles = obs.state.triangles if obs.state is not None else None
        current = (obs.target, obs.reach_maps, triangles)
        if len(self._static) == 3 and all(_same(a, b) for a, b in zip(current, self._static, strict=True)):
            return self._statics
        self._static, self._statics = current, self._statics + 1
        target = obs.target
        self._json(TOPIC.STATIC, self._statics, obs.sim_time_s, {
            "static": self._statics,
            "target": None if target is None else {
                "mask": msg.encode_array(target.mask),
                "particle_positions": msg.encode_array(target.particle_positions),
                "keypoints_world": {k: msg.encode_array(v) for k, v in target.keypoints_world.items()},
                "keypoints_pixel": {k: msg.encode_array(v) for k, v in target.keypoints_pixel.items()},
                "flat_area_m2": target.flat_area_m2},
            "reach_maps": {k: msg.encode_array(v) for k, v in obs.reach_maps.items()},
            "triangles": None if triangles is None else msg.encode_array(triangles),
        })
        return self._statics

    def _planned_keypoints(self, step: StepRecord) -> None:
        """Publish the keypoints a step was planned from, when a detector found them.

        ``info['keypoints']`` (world metres) labelled with ``info['keypoint_source']``: a fold
        planned from a detector's keypoints shows them beside the simulator's.
        """
        planned, source = step.action.info.get("keypoints"), step.action.info.get("keypoint_source")
        if not isinstance(planned, Mapping) or not planned or source in (None, "privileged"):
            return
        t = self._log_time(step.before.sim_time_s)
        world = {str(k): np.asarray(v, np.float64) for k, v in planned.items()}
        names = list(world)
        pixels = world_to_pixel(step.before.camera, np.stack([world[n] for n in names]))
        self._add(TOPIC.KEYPOINTS, step.index, t, msg.encode_keypoints_2d(
            dict(zip(names, pixels, strict=True)), t, source=str(source)))
        self._add(TOPIC.KEYPOINTS_3D, step.index, t,
                  msg.encode_keypoints_3d(world, t, source=str(source)))

    def _observation(self, obs: Observation, step: int) -> int:
        static = self._shared(obs)
        sample = self._next_sample()
        t = self._log_time(obs.sim_time_s)
        keypoints = dict(obs.state.keypoints) if obs.state is not None else {}
        camera = obs.camera
        self._json(TOPIC.SAMPLE, sample, obs.sim_time_s, {
            "sample": sample, "kind": "observation", "step": step, "sim_time_s": obs.sim_time_s,
            "joint_positions": _arrays(obs.joint_positions), "keypoints": _arrays(keypoints),
            "link_poses": {k: msg.encode_array(v) for k, v in obs.link_poses.items()},
            "has_state": obs.state is not None, "static": static,
            "arms": [dataclasses.asdict(arm) for arm in obs.arms],
            "camera": {"width": camera.width, "height": camera.height,
                       "intrinsics": camera.intrinsics, "world_from_camera": camera.world_from_camera},
        })
        frame_id = msg.camera_frame_id()
        self._add(TOPIC.RGB, sample, t, msg.encode_image(obs.rgb, t, frame_id=frame_id))
        self._add(TOPIC.DEPTH, sample, t,
                  msg.encode_image(np.asarray(obs.depth, np.float32), t, frame_id=frame_id))
        mask = np.where(np.asarray(obs.mask, bool), np.uint8(255), np.uint8(0))
        self._add(TOPIC.MASK, sample, t, msg.encode_image(mask, t, frame_id=frame_id))
        self._add(TOPIC.CALIBRATION, sample, t, msg.encode_calibration(camera, t, frame_id=frame_id))
        self._add(TOPIC.TF, sample, t, msg.encode_transforms(t, camera=camera, grippers={},
                                                                 links=obs.link_poses, arms=obs.arms))
        if obs.joint_positions:
            self._add(TOPIC.JOINT_STATES, sample, t, msg.encode_joint_states(obs.joint_positions, t))
        if obs.state is not None:
            if self.config.particles:
                self._add(TOPIC.PARTICLES, sample, t, msg.encode_points(
                    obs.state.particle_positions, t, velocities=obs.state.particle_velocities))
            if obs.state.triangles is not None:
                self._triangles = obs.state.triangles
                if self.config.mesh:
                    self._add(TOPIC.MESH, sample, t,
                              msg.encode_mesh(obs.state.particle_positions, self._triangles, t))
            if keypoints:
                names = list(keypoints)
                pixels = world_to_pixel(camera, np.stack([keypoints[n] for n in names]))
                self._add(TOPIC.KEYPOINTS, sample, t,
                          msg.encode_keypoints_2d(dict(zip(names, pixels, strict=True)), t))
                self._add(TOPIC.KEYPOINTS_3D, sample, t, msg.encode_keypoints_3d(keypoints, t))
        return sample

    def _frame(self, frame: Frame, step: int) -> int:
        sample = self._next_sample()
        t = self._log_time(frame.sim_time_s)
        self._json(TOPIC.SAMPLE, sample, frame.sim_time_s, {
            "sample": sample, "kind": "frame", "step": step, "sim_time_s": frame.sim_time_s,
            "joint_positions": _arrays(frame.joint_positions),
            "gripper_positions": _arrays(frame.gripper_positions),
            "link_poses": {k: msg.encode_array(v) for k, v in frame.link_poses.items()},
            "has_rgb": frame.rgb is not None,
        })
        if self.config.particles:
            self._add(TOPIC.PARTICLES, sample, t, msg.encode_points(frame.particle_positions, t))
        if self.config.mesh and self.config.mesh_frames and self._triangles is not None:
            self._add(TOPIC.MESH, sample, t,
                      msg.encode_mesh(frame.particle_positions, self._triangles, t))
        # the robot's views only when it moved since the last frame (Foxglove keeps the last)
        pose = _key(frame.gripper_positions, frame.link_poses)
        if pose != self._frame_pose:
            self._add(TOPIC.TF, sample, t,
                      msg.encode_transforms(t, camera=None, grippers=frame.gripper_positions,
                                               static=False, links=frame.link_poses))
            if frame.gripper_positions:
                self._add(TOPIC.PICKERS, sample, t, msg.encode_pickers(frame.gripper_positions, t))
        joints = _key(frame.joint_positions)
        if frame.joint_positions and joints != self._frame_joints:
            self._add(TOPIC.JOINT_STATES, sample, t, msg.encode_joint_states(frame.joint_positions, t))
        self._frame_pose, self._frame_joints = pose, joints
        if frame.rgb is not None:
            self._add(TOPIC.RGB, sample, t,
                      msg.encode_image(frame.rgb, t, frame_id=msg.camera_frame_id()))
        return sample

    def _action(self, action: PrimitiveAction, step: int, before: int, sim_time_s: float, *,
                reachable: bool) -> None:
        self._json(TOPIC.ACTION, step, sim_time_s, {
            "step": step, "before": before, "primitive": str(action.kind), "reachable": reachable,
            "picks_world": action.picks_world, "places_world": action.places_world,
            "picks_pixel": action.picks_pixel, "places_pixel": action.places_pixel,
            "arms": list(action.arms), "grasp_keypoints": list(action.grasp_keypoints),
            "choice": _choice(action.choice), "info": _plain_info(action.info),
        })
        t = self._log_time(sim_time_s)
        self._add(TOPIC.ACTION_3D, step, t, msg.encode_action_3d(
            action.picks_world, action.places_world, t, reachable=reachable))
        if not reachable:
            self._add(TOPIC.LOG, step, t, msg.encode_log(
                f"step {step}: {action.kind} unreachable: the arms could not follow its whole "
                "trajectory", t, warning=True))
        if action.choice is not None and action.choice.value_map is not None:
            t = self._log_time(sim_time_s)
            self._add(TOPIC.VALUE_MAP, step, t, msg.encode_image(
                action.choice.value_map, t, frame_id=msg.camera_frame_id()))

    def _next_sample(self) -> int:
        self._last_sample = self._samples
        self._samples += 1
        return self._last_sample


def _key(*parts: Mapping[str, Any]) -> bytes:
    """The bytes of named arrays, to tell whether they changed (names and values)."""
    return b"".join(name.encode() + np.asarray(value, np.float64).tobytes()
                    for part in parts for name, value in sorted(part.items()))


def _same(a: Any, b: Any) -> bool:
    """The same static part: the same object, or two empty mappings (no reach maps)."""
    return a is b or (isinstance(a, Mapping) and isinstance(b, Mapping) and not a and not b)


def _register_schema(writer: Writer, name: str) -> int:
    cls = msg.PROTOBUF_CLASSES.get(name)
    if cls is not None:
        data = build_file_descriptor_set(cls).SerializeToString()
        return writer.register_schema(name=name, encoding="protobuf", data=data)
    return writer.register_schema(name=name, encoding="jsonschema", data=msg.json_schema(name))


def _arrays(values: Mapping[str, Any]) -> dict[str, list[float]]:
    return {str(k): np.asarray(v, np.float64).ravel().tolist() for k, v in values.items()}


def _choice(choice: SpatialChoice | None) -> dict[str, Any] | None:
    """The ``choice`` object of ``/policy/action``; its value map goes to ``/policy/value_map``."""
    if choice is None:
        return None
    return {"transform_index": choice.transform_index, "rotation_rad": choice.rotation_rad,
            "scale": choice.scale, "value": choice.value,
            "has_value_map": choice.value_map is not None}


def _plain_info(info: Mapping[str, Any]) -> Any:
    try:
        return json.loads(msg.dumps(dict(info)))
    except (TypeError, ValueError):
        return {k: repr(v) for k, v in info.items()}


def _decimate(frames: tuple[Frame, ...], rate_hz: float) -> list[Frame]:
    kept: list[Frame] = []
    for frame in frames:
        if kept and rate_hz > 0 and frame.sim_time_s - kept[-1].sim_time_s < 1.0 / rate_hz:
            continue
        kept.append(frame)
    return kept
