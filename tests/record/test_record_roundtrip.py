"""MCAP recorder: exact round trip, Foxglove schema names, monotonic log_time, chunk per step."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.records import Chunk
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap_protobuf.decoder import DecoderFactory

from garmentfw import registry
from garmentfw.keys import SCHEMA, TOPIC
from garmentfw.record import messages as msg
from garmentfw.record.config import McapSinkConfig
from garmentfw.record.reader import iter_episodes, read_episode, scan
from garmentfw.record.sink import McapSink
from garmentfw.registry import ComponentKind
from garmentfw.testing import check_sink
from garmentfw.testing.compare import step_differences
from garmentfw.testing.episodes import demo_episode


@pytest.fixture(scope="module")
def episode():
    return demo_episode(steps=4, seed=3)


EVERY_FRAME = McapSinkConfig(dense_rate_hz=0)  # round trips keep every frame the loop produced


def record(episode, directory, config=None, *, via_frame=True):
    sink = McapSink(config or EVERY_FRAME)
    sink.open(episode.meta, directory)
    for step in episode.steps:
        for frame in step.frames if via_frame else ():
            sink.frame(frame)
        sink.write(step)
    return sink.close()


def test_round_trip_equals_what_was_recorded(episode, tmp_path):
    path = record(episode, tmp_path)
    assert path == tmp_path / "demo-0000.mcap"
    loaded = read_episode(path)
    assert loaded.complete
    assert loaded.meta == episode.meta
    assert len(loaded.steps) == 4
    assert sum(len(s.frames) for s in loaded.steps) == sum(len(s.frames) for s in episode.steps) > 20
    for original, back in zip(episode.steps, loaded.steps, strict=True):
        assert step_differences(original, back) == []
    # the comparison can fail: a changed pixel and a changed metric are both caught
    rgb = episode.steps[1].before.rgb.copy()
    rgb[5, 5, 0] ^= 1
    changed = dataclasses.replace(loaded.steps[1], before=dataclasses.replace(
        loaded.steps[1].before, rgb=rgb), metrics={"coverage": 0.0, "iou": 0.0})
    assert step_differences(episode.steps[1], changed) == [
        "before.rgb", "metrics[coverage]", "metrics[iou]"]


def test_frames_from_the_step_when_sink_frame_was_not_called(episode, tmp_path):
    path = record(episode, tmp_path, via_frame=False)
    loaded = read_episode(path)
    assert [len(s.frames) for s in loaded.steps] == [len(s.frames) for s in episode.steps]
    without = read_episode(path, frames=False)
    assert all(s.frames == () for s in without.steps)
    assert step_differences(dataclasses.replace(episode.steps[2], frames=()),
                            without.steps[2]) == []


def test_dense_rate_limits_frames_per_simulated_second(episode, tmp_path):
    loaded = read_episode(record(episode, tmp_path, McapSinkConfig(dense_rate_hz=4.0)))
    for original, back in zip(episode.steps, loaded.steps, strict=True):
        times = np.array([f.sim_time_s for f in back.frames])
        assert np.all(np.diff(times) >= 0.25 - 1e-9)
        assert 0 < len(back.frames) < len(original.frames)


def test_schema_names_are_foxglove_and_decode_from_the_embedded_schemas(episode, tmp_path):
    path = record(episode, tmp_path)
    found = scan(path)
    schema_of = {c.topic: found.schemas[c.schema_id] for c in found.channels.values()}
    expected = {
        TOPIC.RGB: "foxglove.RawImage", TOPIC.DEPTH: "foxglove.RawImage",
        TOPIC.MASK: "foxglove.RawImage", TOPIC.VALUE_MAP: "foxglove.RawImage",
        TOPIC.CALIBRATION: "foxglove.CameraCalibration", TOPIC.PARTICLES: "foxglove.PointCloud",
        TOPIC.TF: "foxglove.FrameTransforms", TOPIC.JOINT_STATES: "foxglove.JointStates",
        TOPIC.KEYPOINTS: "foxglove.ImageAnnotations", TOPIC.KEYPOINTS_3D: "foxglove.SceneUpdate",
        TOPIC.ACTION_3D: "foxglove.SceneUpdate", TOPIC.LOG: "foxglove.Log",
        TOPIC.PICKERS: "foxglove.SceneUpdate",
    }
    for topic, name in expected.items():
        assert schema_of[topic].name == name
        assert schema_of[topic].encoding == "protobuf"
    for topic in (TOPIC.ACTION, TOPIC.METRICS, TOPIC.SAMPLE):
        assert schema_of[topic].encoding == "jsonschema"
        assert json.loads(schema_of[topic].data)["type"] == "object"
    # a generic decoder that knows nothing of garmentfw rebuilds the messages from the file alone
    with path.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None
        counts = {summary.channels[c].topic: n
                  for c, n in summary.statistics.channel_message_counts.items()}
        decoded = {}
        for _, channel, _, message in reader.iter_decoded_messages(
                topics=[TOPIC.DEPTH, TOPIC.CALIBRATION, TOPIC.JOINT_STATES, TOPIC.PICKERS]):
            decoded.setdefault(channel.topic, message)
    depth = decoded[TOPIC.DEPTH]
    assert (depth.encoding, depth.width, depth.height, depth.step) == ("32FC1", 128, 128, 512)
    first = episode.steps[0].before
    assert np.array_equal(np.frombuffer(depth.data, np.float32).reshape(128, 128), first.depth)
    assert np.allclose(np.array(decoded[TOPIC.CALIBRATION].K).reshape(3, 3),
                       first.camera.intrinsics)
    assert [j.name for j in decoded[TOPIC.JOINT_STATES].joints][:2] == ["left_joint_0",
                                                                       "left_joint_1"]
    pickers = decoded[TOPIC.PICKERS]  # a sphere per picker of the first dense frame that moved
    assert pickers.entities and all(e.id.startswith("picker/") and e.spheres for e in pickers.entities)
    assert counts[TOPIC.METRICS] == counts[TOPIC.ACTION] == 4
    assert counts[TOPIC.DEPTH] == 5  # the reset observation and one after each step
    assert counts[TOPIC.VALUE_MAP] == 2  # the demo's flings carry value maps


def test_log_time_is_sim_time_in_ns_and_never_decreases(episode, tmp_path):
    steps = list(episode.steps)
    # a simulator whose clock jumps back must still give a non-decreasing log_time
    steps[2] = dataclasses.replace(steps[2], frames=(dataclasses.replace(
        steps[2].frames[0], sim_time_s=0.0), *steps[2].frames[1:]))
    path = record(dataclasses.replace(episode, steps=tuple(steps)), tmp_path, via_frame=False)
    found = scan(path)
    times = np.array([m.log_time for m in found.messages])
    assert np.all(np.diff(times) >= 0)
    metrics = [m for m in found.messages if found.topic(m) == TOPIC.METRICS]
    assert [m.log_time for m in metrics] == [round(s.after.sim_time_s * 1e9) for s in steps]
    assert times[-1] == round(steps[-1].after.sim_time_s * 1e9) > 1_000_000_000


def test_every_step_ends_a_chunk(episode, tmp_path):
    path = record(episode, tmp_path, McapSinkConfig(chunk_size_bytes=1 << 30))
    last_topics = []
    channels = {}
    with path.open("rb") as stream:
        for record_ in StreamReader(stream, emit_chunks=True).records:
            if isinstance(record_, Chunk):
                inner = breakup_chunk(record_)
                channels.update({c.id: c.topic for c in inner if hasattr(c, "topic")})
                messages = [r for r in inner if hasattr(r, "log_time") and hasattr(r, "data")]
                last_topics.append(channels[messages[-1].channel_id])
    assert last_topics == [TOPIC.METRICS] * 4


def test_metadata_records(episode, tmp_path):
    found = scan(record(episode, tmp_path))
    info = found.metadata_named("garmentfw.episode")
    assert (info["episode_id"], info["seed"], info["task_id"], info["garment"]) == (
        "demo-0000", "3", episode.meta.task.task_id, "towel")
    assert info["git_revision"] == "0" * 40
    assert json.loads(found.metadata_named("garmentfw.config")["json"]) == episode.meta.config
    assert dict(found.metadata_named("garmentfw.versions")) == {"garmentfw": "0.1.0"}
    assert found.header is not None and found.header.profile == "garmentfw"


def test_iter_episodes_of_a_run_directory(tmp_path):
    for k in (1, 0):
        ep = demo_episode(steps=2, seed=k, dense=False, episode_id=f"ep-{k}")
        record(ep, tmp_path / "run" / "episodes")
    (tmp_path / "run" / "config.yaml").write_text("sim: fake\n")
    episodes = list(iter_episodes(tmp_path / "run"))
    assert [e.meta.episode_id for e in episodes] == ["ep-0", "ep-1"]
    assert [len(e.steps) for e in episodes] == [2, 2]
    assert all(s.frames == () for e in episodes for s in e.steps)


def test_conformance_and_registration(episode):
    check_sink(McapSink, episode.meta, episode.steps, frames=episode.steps[0].frames)
    sinks = registry.components(ComponentKind.SINK)
    assert {"mcap", "lerobot", "none"} <= set(sinks)
    assert isinstance(registry.build(ComponentKind.SINK, "mcap"), McapSink)
    assert registry.build(ComponentKind.SINK, "none").close() is None
    assert "record" in registry.components(ComponentKind.BENCHMARK)


def test_schema_constants_match_the_protobuf_classes():
    from garmentfw.record.messages import PROTOBUF_CLASSES

    for name, cls in PROTOBUF_CLASSES.items():
        assert cls.DESCRIPTOR.full_name == name
    assert SCHEMA.RAW_IMAGE == "foxglove.RawImage"


def _ended_with_an_unreachable_step(episode):
    """The demo with step 1 unreachable (with the primitive's info) and success at the last."""
    steps = list(episode.steps)
    steps[1] = dataclasses.replace(steps[1], reachable=False, truncated=False,
                                   info={"grasped": 12, "wall_s": 0.25, "arm": "left",
                                         "limits": [1, 2]})
    steps[-1] = dataclasses.replace(steps[-1], terminated=True, truncated=False)
    return dataclasses.replace(episode, steps=tuple(steps))


def test_terminated_truncated_reachable_and_info_survive(episode, tmp_path):
    ended = _ended_with_an_unreachable_step(episode)
    loaded = read_episode(record(ended, tmp_path))
    assert [s.reachable for s in loaded.steps] == [True, False, True, True]
    assert [(s.terminated, s.truncated, s.done) for s in loaded.steps] == [
        (False, False, False)] * 3 + [(True, False, True)]
    assert dict(loaded.steps[1].info) == {"grasped": 12, "wall_s": 0.25, "arm": "left",
                                          "limits": [1, 2]}
    assert dict(loaded.steps[0].info) == dict(ended.steps[0].info) != {}  # the fling's own
    for original, back in zip(ended.steps, loaded.steps, strict=True):
        assert step_differences(original, back) == []
    # each new field is compared: flipping one is reported by name
    flipped = dataclasses.replace(loaded.steps[1], reachable=True, terminated=True,
                                  info={"grasped": 13})
    assert step_differences(ended.steps[1], flipped) == ["terminated", "reachable", "info"]
    truncated = read_episode(record(episode, tmp_path / "plain"))
    assert [(s.terminated, s.truncated) for s in truncated.steps][-1] == (False, True)


def test_an_unreachable_action_shows_in_foxglove(episode, tmp_path):
    found = scan(record(_ended_with_an_unreachable_step(episode), tmp_path))
    logs = [(m.sequence, *msg.decode_log(m.data)) for m in found.messages
            if found.topic(m) == TOPIC.LOG]
    assert logs == [
        (1, True, "step 1: pick_place unreachable: the arms could not follow its whole trajectory"),
        (3, False, "step 3: episode terminated (success condition)"),
    ]
    from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

    markers = {m.sequence: SceneUpdate.FromString(m.data).entities[0] for m in found.messages
               if found.topic(m) == TOPIC.ACTION_3D}
    assert sorted(markers) == [0, 1, 2, 3]
    reachable, unreachable = markers[0], markers[1]
    assert (len(reachable.spheres), len(reachable.cubes), len(reachable.texts)) == (2, 0, 0)
    assert (len(unreachable.spheres), len(unreachable.cubes)) == (1, 1)
    assert [t.text for t in unreachable.texts] == ["unreachable"]
    assert unreachable.spheres[0].color.r > 0.9 > 0.2 > unreachable.spheres[0].color.g
    assert reachable.spheres[0].color.g > 0.7 > 0.2 > reachable.spheres[0].color.r
    pick = episode.steps[1].action.picks_world[0]
    position = unreachable.spheres[0].pose.position
    assert np.allclose([position.x, position.y, position.z], pick)
    metrics = [json.loads(m.data) for m in found.messages if found.topic(m) == TOPIC.METRICS]
    assert [m["reachable"] for m in metrics] == [True, False, True, True]
    actions = [json.loads(m.data) for m in found.messages if found.topic(m) == TOPIC.ACTION]
    assert [a["reachable"] for a in actions] == [True, False, True, True]


class _OldSink(McapSink):
    """Writes ``/metrics`` as files recorded before terminated/truncated/reachable/info did."""

    def _json(self, topic, sequence, sim_time_s, value):
        if topic == TOPIC.METRICS:
            value = {k: v for k, v in value.items()
                     if k not in ("terminated", "truncated", "reachable", "info")}
        super()._json(topic, sequence, sim_time_s, value)


def test_files_recorded_with_done_only_still_read(episode, tmp_path):
    sink = _OldSink()
    sink.open(episode.meta, tmp_path)
    for step in _ended_with_an_unreachable_step(episode).steps:
        sink.write(step)
    steps = read_episode(sink.close()).steps
    assert [(s.terminated, s.truncated, s.reachable, dict(s.info)) for s in steps] == [
        (False, False, True, {})] * 3 + [(False, True, True, {})]


def _actions(path):
    found = scan(path)
    return [json.loads(m.data) for m in found.messages if found.topic(m) == TOPIC.ACTION]


def test_spatial_choice_is_an_object_of_the_action_and_its_map_a_topic(episode, tmp_path):
    path = record(episode, tmp_path)
    choices = [a["choice"] for a in _actions(path)]
    assert all("rotation_rad" not in a and "value" not in a for a in _actions(path))
    assert choices[3] is None  # the demo's second pick-and-place chose no transform
    assert [(c["transform_index"], c["scale"], c["has_value_map"]) for c in choices[:3]] == [
        (0, 1.0, True), (1, 1.5, False), (2, 1.0, True)]
    assert choices[2]["rotation_rad"] == 0.5 and choices[1]["value"] == 0.5
    loaded = read_episode(path).steps
    chosen = episode.steps[2].action.choice
    assert np.array_equal(loaded[2].action.choice.value_map, chosen.value_map)
    assert loaded[2].action.choice.value_map.dtype == np.float32
    # the comparison sees inside the choice: a changed value map and a lost choice are caught
    changed = dataclasses.replace(chosen, value_map=chosen.value_map + 1.0)
    assert step_differences(episode.steps[2], dataclasses.replace(
        loaded[2], action=dataclasses.replace(loaded[2].action, choice=changed))) == [
        "action.choice.value_map"]
    assert step_differences(episode.steps[1], dataclasses.replace(
        loaded[1], action=dataclasses.replace(loaded[1].action, choice=None))) == [
        "action.choice"]


class _FlatChoiceSink(McapSink):
    """Writes ``/policy/action`` as files recorded before the choice was a record of its own."""

    def _json(self, topic, sequence, sim_time_s, value):
        if topic == TOPIC.ACTION:
            value = dict(value)
            choice = value.pop("choice") or {}
            for key in ("rotation_rad", "scale", "transform_index", "value"):
                value[key] = choice.get(key)
            value["has_value_map"] = choice.get("has_value_map", False)
        super()._json(topic, sequence, sim_time_s, value)


def test_files_with_the_choice_flat_in_the_action_still_read(episode, tmp_path):
    sink = _FlatChoiceSink(EVERY_FRAME)
    sink.open(episode.meta, tmp_path)
    for step in episode.steps:
        sink.write(step)
    path = sink.close()
    assert _actions(path)[0]["transform_index"] == 0 and "choice" not in _actions(path)[0]
    loaded = read_episode(path).steps
    for original, back in zip(episode.steps, loaded, strict=True):
        assert step_differences(original, back) == []
    assert loaded[3].action.choice is None and loaded[2].action.choice.value_map is not None
