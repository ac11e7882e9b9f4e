"""MCAP -> LeRobot v3: loads offline, values equal the MCAP's, atomic on failure, the recorder."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from garmentfw.cli.main import main
from garmentfw.errors import RecordingError
from garmentfw.export.config import LeRobotSinkConfig
from garmentfw.export.frames import action_vector, layout_of
from garmentfw.export.lerobot import DatasetBuilder, export_lerobot
from garmentfw.export.sink import LeRobotSink
from garmentfw.keys import (
    ACTION,
    ACTION_NAMES,
    DECISION,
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
)
from garmentfw.record.reader import read_episode
from garmentfw.record.sink import McapSink
from garmentfw.testing.episodes import demo_episode
from garmentfw.types import PrimitiveAction, PrimitiveKind, SpatialChoice

REPO = "garmentfw/test_demo"
TERMS = ["coverage", "coverage_before", "delta_coverage"]  # CoverageReward's, sorted
FEATURES = {  # feature -> (dtype, shape) of a 128 px dataset of two UR5 arms
    OBS_IMAGE_TOP: ("image", [128, 128, 3]), OBS_DEPTH: ("image", [128, 128, 1]),
    OBS_MASK: ("image", [128, 128, 3]), OBS_CAMERA_INTRINSICS: ("float32", [9]),
    OBS_CAMERA_POSE: ("float32", [16]), DECISION: ("bool", [1]), OBS_STATE: ("float32", [12]),
    ACTION: ("float32", [26]), NEXT_REWARD: ("float32", [1]), NEXT_REWARD_TERMS: ("float32", [3]),
    **{key: ("bool", [1]) for key in (NEXT_DONE, NEXT_TERMINATED, NEXT_TRUNCATED, NEXT_REACHABLE,
                                      NEXT_SUCCESS)},
}


@pytest.fixture(autouse=True)
def _offline(monkeypatch):
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")


def _record(episode, directory):
    sink = McapSink()
    sink.open(episode.meta, directory)
    for step in episode.steps:
        sink.write(step)
    return sink.close()


def _with_endings(episode, *, unreachable, terminated):
    """``episode`` with the step ``unreachable`` (None: none) and a success at its last step."""
    steps = [dataclasses.replace(s, reachable=s.index != unreachable) for s in episode.steps]
    if terminated:
        steps[-1] = dataclasses.replace(steps[-1], terminated=True, truncated=False)
    return dataclasses.replace(episode, steps=tuple(steps))


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """Two episodes: ep-0 truncated by the step limit with step 1 unreachable; ep-1 terminated."""
    run = tmp_path_factory.mktemp("run")
    for k in range(2):
        episode = demo_episode(steps=3 + k, seed=k, dense=False, episode_id=f"ep-{k}")
        _record(_with_endings(episode, unreachable=1 if k == 0 else None, terminated=k == 1),
                run / "episodes")
    return run


def _load(root, **kwargs):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    return LeRobotDataset(REPO, root=root, video_backend="pyav", **kwargs)


def _flag(item, key):
    return bool(item[key].item())


def _image(item):
    return (item[OBS_IMAGE_TOP].permute(1, 2, 0).numpy() * 255).round().astype(np.int16)


def test_exported_dataset_loads_offline_and_equals_the_mcap(run_dir, tmp_path, capsys):
    assert main(["export", "lerobot", str(run_dir), str(tmp_path), "--repo-id", REPO]) == 0
    assert "wrote 2 episodes, 7 frames" in capsys.readouterr().out
    root = tmp_path / REPO
    info = json.loads((root / "meta" / "info.json").read_text())
    assert (info["codebase_version"], info["fps"], info["total_episodes"],
            info["total_frames"]) == ("v3.0", 1, 2, 7)
    assert info["features"][ACTION]["names"] == ACTION_NAMES
    ours = {key: (f["dtype"], f["shape"]) for key, f in info["features"].items() if key in FEATURES}
    assert ours == FEATURES
    assert info["features"][NEXT_REWARD_TERMS]["names"] == TERMS
    assert info["features"][OBS_DEPTH]["dtype"] == "image"
    assert info["features"][OBS_DEPTH]["info"] == {"is_depth_map": True, "depth_unit": "m"}
    assert [p.name for p in tmp_path.glob(".*")] == []  # no partial folder left
    dataset = _load(root, depth_output_unit="m")
    millimetres = _load(root)  # lerobot's default unit for depth
    assert len(dataset) == 7
    index = 0
    for path in sorted((run_dir / "episodes").glob("*.mcap")):
        episode = read_episode(path)
        for step in episode.steps:
            item = dataset[index]
            assert int(item["episode_index"]) == int(path.stem[-1])
            assert item["task"] == "unfold the towel"
            assert np.array_equal(_image(item), step.before.rgb)
            depth = item[OBS_DEPTH].numpy()
            assert depth.shape == (1, 128, 128) and depth.dtype == np.float32
            assert np.array_equal(depth[0], step.before.depth)  # metres, bit for bit
            depth_mm = millimetres[index][OBS_DEPTH].numpy()[0]
            assert np.abs(depth_mm - 1000.0 * step.before.depth).max() < 1e-3
            mask = item[OBS_MASK].numpy()  # (3, H, W) in [0, 1]: 1 on the garment, exactly
            assert mask.shape == (3, 128, 128) and set(np.unique(mask)) <= {0.0, 1.0}
            assert all(np.array_equal(channel > 0.5, step.before.mask) for channel in mask)
            camera = step.before.camera
            assert np.array_equal(item[OBS_CAMERA_INTRINSICS].numpy(),
                                  camera.intrinsics.astype(np.float32).ravel())
            assert np.array_equal(item[OBS_CAMERA_POSE].numpy(),
                                  camera.world_from_camera.astype(np.float32).ravel())
            assert np.array_equal(item[NEXT_REWARD_TERMS].numpy(),
                                  np.array([step.reward_terms[n] for n in TERMS], np.float32))
            assert _flag(item, DECISION)  # one frame per primitive: all decisions
            assert np.array_equal(item[OBS_STATE].numpy(), np.zeros(12, np.float32))
            assert np.array_equal(item[ACTION].numpy(), action_vector(step.action))
            assert float(item[NEXT_REWARD]) == np.float32(step.reward)
            assert _flag(item, NEXT_DONE) == step.done
            assert _flag(item, NEXT_TERMINATED) == step.terminated
            assert _flag(item, NEXT_TRUNCATED) == step.truncated
            assert _flag(item, NEXT_REACHABLE) == step.reachable
            assert _flag(item, NEXT_SUCCESS) == (step.metrics["coverage"] >= 0.9)
            index += 1
    assert index == 7
    flags = {key: [_flag(dataset[i], key) for i in range(7)]
             for key in (NEXT_DONE, NEXT_TERMINATED, NEXT_TRUNCATED, NEXT_REACHABLE)}
    assert flags == {  # ep-0: 3 steps, truncated, step 1 unreachable; ep-1: 4 steps, terminated
        NEXT_DONE: [False, False, True, False, False, False, True],
        NEXT_TERMINATED: [False] * 6 + [True],
        NEXT_TRUNCATED: [False, False, True] + [False] * 4,
        NEXT_REACHABLE: [True, False] + [True] * 5,
    }


def test_action_vector_layout():
    action = PrimitiveAction(
        kind=PrimitiveKind.PICK_PLACE, picks_world=np.array([[0.1, -0.2, 0.0]]),
        places_world=np.array([[0.3, 0.4, 0.05]]), picks_pixel=np.array([[10.0, 20.0]]),
        arms=("right",),
        choice=SpatialChoice(transform_index=7, rotation_rad=0.5, scale=1.5, value=0.2))
    v = dict(zip(ACTION_NAMES, action_vector(action).tolist(), strict=True))
    assert len(ACTION_NAMES) == 26
    assert (v["primitive"], v["num_grasps"], v["arm_0"], v["arm_1"]) == (1, 1, 1, -1)
    assert np.allclose([v["pick_0.x_m"], v["pick_0.y_m"], v["place_0.z_m"]], [0.1, -0.2, 0.05])
    assert (v["pick_0.row_px"], v["pick_0.col_px"], v["place_0.row_px"]) == (10, 20, -1)
    assert (v["pick_1.x_m"], v["pick_1.row_px"]) == (0, -1)
    assert v["rotation_rad"] == 0.5 and v["scale"] == 1.5
    fling = PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=np.zeros((2, 3)))
    f = dict(zip(ACTION_NAMES, action_vector(fling).tolist(), strict=True))
    assert (f["primitive"], f["num_grasps"], f["arm_0"], f["scale"]) == (0, 2, -1, 1)
    assert f["rotation_rad"] == 0  # no spatial choice: the neutral rotation and scale
    with pytest.raises(RecordingError, match="3 grasps"):
        action_vector(PrimitiveAction(kind=PrimitiveKind.FOLD_STEP, picks_world=np.zeros((3, 3))))


def test_failed_export_leaves_nothing(run_dir, tmp_path, capsys):
    bad = tmp_path / "bad"
    bad.mkdir()
    good = sorted((run_dir / "episodes").glob("*.mcap"))
    data = good[1].read_bytes()
    (bad / "zz-truncated.mcap").write_bytes(data[: len(data) // 2])
    out = tmp_path / "out"
    argv = ["export", "lerobot", str(good[0]), str(bad / "zz-truncated.mcap"), str(out),
            "--repo-id", REPO]
    assert main(argv) == 2
    assert "truncated" in capsys.readouterr().err
    assert not out.exists()  # neither the dataset, its partial sibling, nor their folders
    assert main(["export", "lerobot", str(good[0]), str(out), "--repo-id", "../x"]) == 2
    assert main(["export", "lerobot", str(tmp_path / "nothing"), str(out), "--repo-id", REPO]) == 2
    (out / REPO).mkdir(parents=True)
    with pytest.raises(RecordingError, match="already exists"):
        export_lerobot(good[0], out, REPO)


def test_dense_frames_and_videos(tmp_path):
    episode = _with_endings(demo_episode(steps=2, seed=1), unreachable=0, terminated=False)
    rng = np.random.default_rng(0)
    steps = tuple(dataclasses.replace(s, frames=tuple(
        dataclasses.replace(f, rgb=rng.integers(0, 255, (128, 128, 3), dtype=np.uint8))
        for f in s.frames[:3])) for s in episode.steps)
    builder = DatasetBuilder(tmp_path / REPO, REPO, fps=10, use_videos=True, dense=True)
    assert builder.add_episode(episode.meta, steps) == 2 * (1 + 3)
    builder.finish()
    info = json.loads((tmp_path / REPO / "meta" / "info.json").read_text())
    assert info["features"][OBS_IMAGE_TOP]["dtype"] == "video"
    assert info["features"][OBS_IMAGE_TOP]["info"]["video.codec"] == "av1"
    dataset = _load(tmp_path / REPO)
    assert len(dataset) == 8
    rewards = [float(dataset[i][NEXT_REWARD]) for i in range(8)]
    assert rewards[:3] == [0.0, 0.0, 0.0]
    assert rewards[3] == pytest.approx(steps[0].reward)
    assert [_flag(dataset[i], NEXT_DONE) for i in range(8)] == [False] * 7 + [True]
    assert [_flag(dataset[i], NEXT_TRUNCATED) for i in range(8)] == [False] * 7 + [True]
    assert [_flag(dataset[i], DECISION) for i in range(8)] == [True, False, False, False] * 2
    for i, step in ((3, steps[0]), (7, steps[1])):  # the terms on the primitive's last frame
        assert np.array_equal(dataset[i][NEXT_REWARD_TERMS].numpy(),
                              np.array([step.reward_terms[n] for n in TERMS], np.float32))
    assert not dataset[5][NEXT_REWARD_TERMS].numpy().any()  # and 0 on its earlier frames
    for i, step in ((1, steps[0]), (6, steps[1])):  # dense frames: the decision's mask and camera
        assert np.array_equal(dataset[i][OBS_MASK].numpy()[0] > 0.5, step.before.mask)
        assert np.array_equal(dataset[i][OBS_CAMERA_POSE].numpy(),
                              step.before.camera.world_from_camera.astype(np.float32).ravel())
    # the unreachable first primitive: every one of its frames says so
    assert [_flag(dataset[i], NEXT_REACHABLE) for i in range(8)] == [False] * 4 + [True] * 4
    info_depth = info["features"][OBS_DEPTH]
    assert (info_depth["dtype"], info_depth["info"]["is_depth_map"]) == ("image", True)
    assert np.array_equal(_load(tmp_path / REPO, depth_output_unit="m")[5][OBS_DEPTH].numpy()[0],
                          steps[1].before.depth)  # dense frames carry the decision's depth
    decision = _image(dataset[4])
    assert np.abs(decision - steps[1].before.rgb).mean() < 6.0  # AV1 is lossy


def test_lerobot_recorder_writes_the_dataset_during_the_run(tmp_path):
    sink = LeRobotSink(LeRobotSinkConfig(repo_id=REPO, root=str(tmp_path / "ds")))
    for k in range(2):
        episode = demo_episode(steps=2, seed=k, dense=False, episode_id=f"ep-{k}")
        sink.open(episode.meta, tmp_path / "episodes")
        for step in episode.steps:
            sink.write(step)
        assert sink.close() == tmp_path / "ds"
    assert not (tmp_path / "ds").exists()  # appears only when the run finishes
    assert sink.finish() == tmp_path / "ds"
    assert sink.finish() is None
    default = LeRobotSink(LeRobotSinkConfig(repo_id=REPO))
    default.open(episode.meta, tmp_path / "run" / "episodes")
    default.write(episode.steps[0])
    default.close()
    assert default.finish() == tmp_path / "run" / "lerobot" / REPO
    dataset = _load(tmp_path / "ds")
    assert (len(dataset), dataset.meta.total_episodes) == (4, 2)
    assert np.array_equal(dataset[3][ACTION].numpy(), action_vector(episode.steps[1].action))


def test_layout_of_a_robot_without_joint_angles():
    step = demo_episode(steps=1, dense=False).steps[0]
    bare = dataclasses.replace(step.before, joint_positions={})
    layout = layout_of(dataclasses.replace(step, before=bare))
    assert layout.features()[OBS_STATE]["shape"] == (1,)
    full = layout_of(step)
    assert full.features()[OBS_STATE]["names"][:2] == ["left.joint_0.rad", "left.joint_1.rad"]
    with pytest.raises(RecordingError, match="has 3 joints"):
        full.state({"left": np.zeros(3), "right": np.zeros(6)})


def test_reward_terms_are_fixed_by_the_first_step(tmp_path):
    steps = demo_episode(steps=2, dense=False).steps
    layout = layout_of(steps[0])
    assert layout.term_names == tuple(TERMS)
    assert layout.features()[NEXT_REWARD_TERMS]["names"] == TERMS
    assert np.array_equal(layout.terms(dataclasses.replace(steps[0], reward_terms={
        "delta_coverage": 0.25, "coverage": 1.0, "coverage_before": 0.75, "note": "text"})),
        np.array([1.0, 0.75, 0.25], np.float32))  # sorted names; a non-numeric term is no term
    other = dataclasses.replace(steps[1], reward_terms={"r_c": 0.5})
    with pytest.raises(RecordingError, match=r"reward terms \['r_c'\].*separate datasets") as e:
        layout.terms(other)
    assert "\n" not in str(e.value)
    none = layout_of(dataclasses.replace(steps[0], reward_terms={}))
    spec = none.features()[NEXT_REWARD_TERMS]
    assert (spec["shape"], spec["names"]) == ((1,), ["none"])
    assert np.array_equal(none.terms(dataclasses.replace(steps[0], reward_terms={})), np.zeros(1))
    builder = DatasetBuilder(tmp_path / REPO, REPO)
    episode = demo_episode(steps=2, dense=False)
    with pytest.raises(RecordingError, match="separate datasets"):
        builder.add_episode(episode.meta, (episode.steps[0], other))
    builder.abort()
    assert not (tmp_path / "garmentfw").exists()
