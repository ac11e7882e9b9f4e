"""The cloth mesh and robot links in a recording (for viewing the episode in Foxglove)."""

import dataclasses

import numpy as np
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from garmentfw.keys import TOPIC
from garmentfw.record.config import McapSinkConfig
from garmentfw.record.sink import McapSink
from garmentfw.testing.episodes import demo_episode


def _messages(path, topic):
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        return [m for _, _, _, m in reader.iter_decoded_messages(topics=[topic])]


def _record(episode, directory, config):
    sink = McapSink(config)
    sink.open(episode.meta, directory)
    for step in episode.steps:
        sink.write(step)
    return sink.close()


def test_mesh_is_a_triangle_list_of_the_state(tmp_path):
    episode = demo_episode(steps=2, seed=1)
    state = episode.steps[0].before.state
    assert state.triangles is not None
    path = _record(episode, tmp_path, McapSinkConfig())
    meshes = _messages(path, TOPIC.MESH)
    assert len(meshes) == 3  # the first observation, then the one after each step
    triangles = meshes[0].entities[0].triangles[0]
    assert len(triangles.points) == 3 * len(state.triangles)
    first = state.particle_positions[state.triangles[0, 0]]
    np.testing.assert_allclose([triangles.points[0].x, triangles.points[0].y, triangles.points[0].z],
                               first, atol=1e-6)
    assert _messages(_record(episode, tmp_path / "off", McapSinkConfig(mesh=False)), TOPIC.MESH) == []


def test_link_poses_go_to_tf(tmp_path):
    episode = demo_episode(steps=1, seed=2)
    pose = np.eye(4)
    pose[:3, 3] = (0.5, -0.2, 0.3)
    step = episode.steps[0]
    before = dataclasses.replace(step.before, link_poses={"left/wrist_3_link": pose})
    episode = dataclasses.replace(episode, steps=[dataclasses.replace(step, before=before)])
    transforms = _messages(_record(episode, tmp_path, McapSinkConfig()), TOPIC.TF)
    links = [t for m in transforms for t in m.transforms if t.child_frame_id == "left/wrist_3_link"]
    assert links and (links[0].translation.x, links[0].translation.y, links[0].translation.z) == (0.5, -0.2, 0.3)


def test_the_vectorised_mesh_is_the_message_built_point_by_point():
    from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

    from garmentfw.record import messages

    rng = np.random.default_rng(3)
    positions = rng.normal(size=(40, 3))
    positions[0] = (0.0, -0.0, 1e-300)  # zeros and a denormal-scale value survive the wire form
    triangles = rng.integers(0, 40, size=(25, 3))
    made = SceneUpdate.FromString(messages.encode_mesh(positions, triangles, 7))
    expected = SceneUpdate.FromString(messages.encode_mesh(positions, triangles, 7))
    expected.entities[0].triangles[0].ClearField("points")
    for x, y, z in positions[triangles.reshape(-1)].tolist():
        point = expected.entities[0].triangles[0].points.add()
        point.x, point.y, point.z = x, y, z
    assert made == expected
    assert len(made.entities[0].triangles[0].points) == 75


def test_the_static_record_is_written_once_per_episode(tmp_path):
    episode = demo_episode(steps=3, seed=2)
    assert not episode.steps[0].before.reach_maps  # each observation has its own empty mapping
    path = _record(episode, tmp_path, McapSinkConfig())
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        statics = [m for _, channel, m in reader.iter_messages() if channel.topic == TOPIC.STATIC]
    assert len(statics) == 1
