"""A LeRobot dataset exported by garmentfw as training transitions: values equal the MCAP's."""

from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
import pytest

from garmentfw.errors import ConfigError
from garmentfw.export import export_lerobot
from garmentfw.keys import DECISION, NEXT_REWARD_TERMS, OBS_MASK
from garmentfw.learning.lerobot_data import is_lerobot_dataset, lerobot_transitions
from garmentfw.record import read_episode
from garmentfw.record.sink import McapSink
from garmentfw.spatial import action_offsets_px, decode_action, transform_set
from garmentfw.testing.episodes import demo_episode
from garmentfw.types import PrimitiveAction, PrimitiveKind

REPO = "garmentfw/test_learn"
TRANSFORMS = transform_set("standard")
FLING_K = 9 * 5 + 1  # rotation 22.5 deg, scale 1.0: its mirror (-157.5 deg) may not fling
PLACE_K = 3 * 5 + 2  # rotation -112.5 deg, scale 1.5
# per step: a decoded fling, a decoded pick-and-place, a fold (not spatial), a 40 px move (too
# far from any action of the set), a decoded fling again
ACTIONS = ("fling", "pick_place", "fold", "far", "fling")


@pytest.fixture(autouse=True)
def _offline(monkeypatch):
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")


def _action(what, step):
    before = step.before
    if what == "fling":
        return decode_action(TRANSFORMS, before, PrimitiveKind.FLING, FLING_K, 60 + step.index,
                             62, arms=("left", "right"))
    if what == "pick_place":
        return decode_action(TRANSFORMS, before, PrimitiveKind.PICK_PLACE, PLACE_K, 70, 55,
                             arms=("right",))
    pick, place = np.array([[0.0, 0.0, 0.0]]), np.array([[0.1, 0.0, 0.0]])
    if what == "fold":
        return PrimitiveAction(kind=PrimitiveKind.FOLD_STEP, picks_world=pick, places_world=place)
    return PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=pick, places_world=place,
                           picks_pixel=np.array([[64.0, 40.0]]),
                           places_pixel=np.array([[64.0, 80.0]]), arms=("left",))


def _episode(episode_id, seed):
    """A demo episode whose actions are those of :data:`ACTIONS`, with dense images."""
    episode = demo_episode(steps=len(ACTIONS), seed=seed, dense=True, episode_id=episode_id)
    rng = np.random.default_rng(seed)
    steps = tuple(dataclasses.replace(
        step, action=_action(what, step), frames=tuple(
            dataclasses.replace(f, rgb=rng.integers(0, 255, (128, 128, 3), dtype=np.uint8))
            for f in step.frames[: 1 + step.index % 2]))
        for what, step in zip(ACTIONS, episode.steps, strict=True))
    return dataclasses.replace(episode, steps=steps)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """An MCAP run of two episodes and its LeRobot exports, with and without dense frames."""
    run = tmp_path_factory.mktemp("run")
    for k in range(2):
        episode = _episode(f"ep-{k}", k)
        sink = McapSink()
        sink.open(episode.meta, run / "episodes")
        for step in episode.steps:
            sink.write(step)
        sink.close()
    out = tmp_path_factory.mktemp("lerobot")
    sparse = export_lerobot(run, out / "sparse", REPO).root
    dense = export_lerobot(run, out / "dense", REPO, dense=True).root
    return run, sparse, dense


def _points(k, row, col, kind):
    """The observation pixels an action of the set decodes to, as a set for a fling."""
    points = TRANSFORMS.to_original(k, np.array([row, col], float) + action_offsets_px(
        TRANSFORMS, kind))
    return points[np.lexsort(points.T[::-1])] if kind is PrimitiveKind.FLING else points


def test_transitions_equal_the_recorded_steps(run):
    mcap, sparse, _ = run
    data = lerobot_transitions(sparse, TRANSFORMS, max_error_px=1.0)
    assert (data.episodes, len(data.transitions), data.encoded) == (2, 6, 6)
    assert (data.too_far, data.not_spatial) == (2, 2)
    episodes = [read_episode(p) for p in sorted((mcap / "episodes").glob("*.mcap"))]
    expected = [(e, s) for e, episode in enumerate(episodes) for s in episode.steps
                if ACTIONS[s.index] in ("fling", "pick_place")]
    assert len(expected) == len(data.transitions)
    for (e, step), t in zip(expected, data.transitions, strict=True):
        assert (t.episode_id, t.step_index) == (f"lerobot_{e:06d}", step.index)
        assert t.kind is step.action.kind
        assert np.array_equal(t.rgb, step.before.rgb) and t.rgb.dtype == np.uint8
        assert np.array_equal(t.depth, step.before.depth) and t.depth.dtype == np.float32
        assert np.array_equal(t.mask, step.before.mask) and t.mask.dtype == bool
        recorded = step.action.info["transformed_pixel"]
        assert [t.transform_index, *t.pixel] == recorded
        assert np.allclose(_points(t.transform_index, *t.pixel, t.kind),
                           _points(*recorded, t.kind))
        assert t.reward == np.float32(step.reward)
        assert set(t.reward_terms) == {"coverage", "coverage_before", "delta_coverage"}
        for name, value in step.reward_terms.items():
            assert t.reward_terms[name] == np.float32(value)
        assert (t.terminated, t.truncated, t.reachable) == (
            step.terminated, step.truncated, step.reachable)
        assert np.allclose(t.intrinsics, step.before.camera.intrinsics, rtol=1e-6)
        assert np.allclose(t.world_from_camera, step.before.camera.world_from_camera, atol=1e-6)
    assert [t.truncated for t in data.transitions] == [False, False, True] * 2
    assert [t.step_index for t in data.transitions] == [0, 1, 4] * 2


def test_dense_frames_give_the_same_transitions(run):
    _, sparse, dense = run
    info = json.loads((dense / "meta" / "info.json").read_text())
    assert info["total_frames"] > 10  # the dense frames are there
    a = lerobot_transitions(sparse, TRANSFORMS, max_error_px=1.0).transitions
    b = lerobot_transitions(dense, TRANSFORMS, max_error_px=1.0).transitions
    assert len(a) == len(b) == 6
    for x, y in zip(a, b, strict=True):
        assert (x.episode_id, x.step_index, x.transform_index, x.pixel) == (
            y.episode_id, y.step_index, y.transform_index, y.pixel)
        assert np.array_equal(x.rgb, y.rgb) and np.array_equal(x.mask, y.mask)
        assert (x.reward, dict(x.reward_terms), x.truncated, x.reachable) == (
            y.reward, dict(y.reward_terms), y.truncated, y.reachable)


def test_a_looser_bound_keeps_the_far_action(run):
    _, sparse, _ = run
    data = lerobot_transitions(sparse, TRANSFORMS, max_error_px=100.0)
    assert (len(data.transitions), data.too_far, data.not_spatial) == (8, 0, 2)
    assert data.summary()["offline_transitions"] == 8


def test_an_old_export_and_no_transform_set_are_refused(run, tmp_path):
    _, sparse, _ = run
    assert is_lerobot_dataset(sparse) and not is_lerobot_dataset(tmp_path)
    with pytest.raises(ConfigError, match="carries no transform index"):
        lerobot_transitions(sparse, None, max_error_px=1.0)
    old = tmp_path / "old"
    (old / "meta").mkdir(parents=True)
    info = json.loads((sparse / "meta" / "info.json").read_text())
    for key in (OBS_MASK, DECISION, NEXT_REWARD_TERMS):
        del info["features"][key]
    (old / "meta" / "info.json").write_text(json.dumps(info))
    missing = "exported without observation.images.mask/decision/next.reward_terms;"
    with pytest.raises(ConfigError, match=re.escape(missing)) as caught:
        lerobot_transitions(old, TRANSFORMS, max_error_px=1.0)
    assert "\n" not in str(caught.value) and "garmentfw export lerobot" in str(caught.value)
    with pytest.raises(ConfigError, match="not a LeRobot dataset"):
        lerobot_transitions(tmp_path, TRANSFORMS, max_error_px=1.0)
    small = transform_set("standard", image_size=(64, 64))
    with pytest.raises(ConfigError, match=r"image_size=\(128, 128\)"):
        lerobot_transitions(sparse, small, max_error_px=1.0)


def _same_transitions(got, want):
    assert len(got) <= len(want)
    for a, b in zip(got, want, strict=False):
        assert (a.episode_id, a.step_index, a.kind, a.transform_index, a.pixel) == (
            b.episode_id, b.step_index, b.kind, b.transform_index, b.pixel)
        assert a.reward == b.reward and np.array_equal(a.rgb, b.rgb)


def test_an_mcap_cut_at_100_offsets_trains_on_its_complete_steps_or_is_refused(run, tmp_path):
    from garmentfw.learning import load_offline

    mcap, _, _ = run
    source = sorted((mcap / "episodes").glob("*.mcap"))[0]
    whole = source.read_bytes()
    want = load_offline([source], TRANSFORMS, max_error_px=1.0).transitions
    offsets = np.random.default_rng(3).integers(0, len(whole), 100)
    kept, refused = [], 0
    for offset in offsets:
        cut = tmp_path / f"cut-{offset}.mcap"
        cut.write_bytes(whole[:offset])
        try:
            got = load_offline([cut], TRANSFORMS, max_error_px=1.0).transitions
        except ConfigError as error:
            assert "\n" not in str(error) and str(cut) in str(error), error
            refused += 1
        else:
            _same_transitions(got, want)  # a prefix of the whole file's, every step complete
            kept.append(len(got))
        cut.unlink()
    assert refused + len(kept) == 100 and kept and min(kept) < len(want)


def test_a_lerobot_dataset_missing_a_file_is_refused_in_one_line(run, tmp_path):
    import shutil

    from garmentfw.learning import load_offline

    _, sparse, _ = run
    want = load_offline([sparse], TRANSFORMS, max_error_px=1.0).transitions
    files = sorted(p.relative_to(sparse) for p in sparse.rglob("*") if p.is_file())
    assert len(files) >= 4
    refused = set()
    for missing in files:
        copy = tmp_path / "copy"
        shutil.copytree(sparse, copy)
        (copy / missing).unlink()
        try:
            got = load_offline([copy], TRANSFORMS, max_error_px=1.0).transitions
        except ConfigError as error:
            assert "\n" not in str(error), (missing, error)
            refused.add(str(missing))
        else:  # a file the transitions do not need (the card, the statistics)
            assert len(got) == len(want), missing
            _same_transitions(got, want)
        shutil.rmtree(copy)
    assert {"meta/info.json", "meta/tasks.parquet", "meta/episodes/chunk-000/file-000.parquet",
            "data/chunk-000/file-000.parquet"} <= refused
