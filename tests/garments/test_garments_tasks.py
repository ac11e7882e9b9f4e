"""Task generation, the stored test sets (checksums) and the initial-state cache."""

from __future__ import annotations

import io
import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from garmentfw.core.task import TaskSampler
from garmentfw.errors import ConfigError
from garmentfw.garments import build_mesh
from garmentfw.tasks import (
    DROP_HEIGHT_M,
    EASY_DRAG_M,
    EASY_LIFT_M,
    EASY_ROTATION_RAD,
    MASS_KG,
    STIFFNESS,
    TRANSLATE_M,
    GeneratedTaskSampler,
    GeneratedTasksConfig,
    InitialStateCache,
    StoredTaskSampler,
    StoredTasksConfig,
    dataset_dir,
    load_task_set,
    make_task,
    set_name,
)
from garmentfw.tasks.store import sha256
from garmentfw.types import CrumpleDrag, CrumpleDrop, Difficulty, Split

CATEGORIES = ("long_sleeve", "pants", "skirt", "tshirt", "towel")


def test_garments_tasks_deterministic_and_in_range() -> None:
    tasks = [make_task("long_sleeve", "train", i) for i in range(60)]
    again = make_task("long_sleeve", "train", 17)
    assert again == tasks[17] and again.crumple == tasks[17].crumple
    assert len({t.seed for t in tasks}) == 60
    for t in tasks:
        assert MASS_KG[0] <= t.mass_kg <= MASS_KG[1]
        assert STIFFNESS[0] <= t.stiffness <= STIFFNESS[1]
        c = t.crumple
        assert isinstance(c, CrumpleDrop) and t.difficulty is Difficulty.HARD
        assert DROP_HEIGHT_M[0] <= c.drop_height_m <= DROP_HEIGHT_M[1]
        assert -math.pi <= c.rotation_rad <= math.pi
        assert TRANSLATE_M[0] <= math.hypot(c.translate_x_m, c.translate_y_m) <= TRANSLATE_M[1]
        assert 0 <= c.lift_particle < build_mesh(t.garment).particle_count
    for t in (make_task("towel", Split.TRAIN, i, difficulty=Difficulty.EASY) for i in range(20)):
        c = t.crumple
        assert isinstance(c, CrumpleDrag) and t.difficulty is Difficulty.EASY
        assert EASY_LIFT_M[0] <= c.lift_m <= EASY_LIFT_M[1]
        assert EASY_DRAG_M[0] <= math.hypot(c.drag_x_m, c.drag_y_m) <= EASY_DRAG_M[1]
        assert abs(c.rotation_rad) <= EASY_ROTATION_RAD
        assert TRANSLATE_M[0] <= math.hypot(c.translate_x_m, c.translate_y_m) <= TRANSLATE_M[1]
    # strings are the enums' values: the same task either way
    assert make_task("towel", "train", 3, difficulty="easy") == make_task(
        "towel", Split.TRAIN, 3, difficulty=Difficulty.EASY)
    # test tasks use the held-out shapes, in order
    test_task = make_task("pants", "test", 4)
    assert test_task.garment.shape_id == "pants/test/00004"
    assert test_task.garment.split is Split.TEST and test_task.difficulty is Difficulty.HARD


def test_garments_tasks_sampler_uses_only_its_rng() -> None:
    sampler = GeneratedTaskSampler(GeneratedTasksConfig(category="skirt"))
    assert isinstance(sampler, TaskSampler)
    a = [sampler.sample(np.random.default_rng(5)).task_id for _ in range(3)]
    assert len(set(a)) == 1
    assert len(sampler) == 2000
    with pytest.raises(ConfigError, match=r"unknown difficulty 'medium'; use one of hard, easy"):
        GeneratedTaskSampler(GeneratedTasksConfig(difficulty="medium"))  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"unknown split 'tset'; use one of train, test"):
        make_task("towel", "tset", 0)


@pytest.mark.parametrize("category", CATEGORIES)
def test_garments_stored_test_sets(category: str) -> None:
    sampler = StoredTaskSampler(StoredTasksConfig(category=category))
    assert isinstance(sampler, TaskSampler)
    assert len(sampler) == 50
    for task in sampler.tasks:
        pos = task.initial_positions
        assert pos is not None and pos.shape == (build_mesh(task.garment).particle_count, 3)
        assert task.garment.split is Split.TEST and task.difficulty is Difficulty.HARD
        assert isinstance(task.crumple, CrumpleDrop)
        assert pos[:, 2].min() >= 0.0 and pos[:, 2].max() < 0.5  # settled on the table
        assert np.abs(pos[:, :2]).max() < 0.72  # inside the camera view
    assert sampler.sample(np.random.default_rng(0)) in sampler.tasks


def test_garments_stored_set_flat_starts_every_garment_in_its_canonical_pose() -> None:
    crumpled = StoredTaskSampler(StoredTasksConfig(category="pants"))
    flat = StoredTaskSampler(StoredTasksConfig(category="pants", flat=True))
    assert [t.task_id for t in flat.tasks] == [t.task_id for t in crumpled.tasks]
    for a, b in zip(crumpled.tasks[:5], flat.tasks[:5], strict=True):
        assert a.garment == b.garment and a.mass_kg == b.mass_kg
        assert b.initial_positions is not None
        assert np.array_equal(b.initial_positions, build_mesh(b.garment).rest_positions)
        assert not np.allclose(a.initial_positions, b.initial_positions)


def test_garments_stored_set_checksum_mismatch(tmp_path: Path) -> None:
    src = dataset_dir() / set_name("towel")
    shutil.copy(src, tmp_path / src.name)
    shutil.copy(dataset_dir() / "checksums.json", tmp_path / "checksums.json")
    assert len(load_task_set(tmp_path / src.name)) == 50
    data = bytearray((tmp_path / src.name).read_bytes())
    data[len(data) // 2] ^= 0xFF
    (tmp_path / src.name).write_bytes(bytes(data))
    with pytest.raises(ConfigError, match="checksum mismatch"):
        load_task_set(tmp_path / src.name)


def _stored_copy(tmp_path: Path, data: bytes) -> Path:
    """A towel task set holding ``data``, with a checksum file that matches it."""
    path = tmp_path / set_name("towel")
    path.write_bytes(data)
    (tmp_path / "checksums.json").write_text(json.dumps({path.name: sha256(path)}))
    return path


def _one_line(error: pytest.ExceptionInfo[ConfigError]) -> str:
    message = str(error.value)
    assert "\n" not in message and "python -m garmentfw_sapien_cloth.solver.testsets" in message
    return message


@pytest.mark.parametrize("damage", ["truncated", "flipped", "not_zip", "no_positions"])
def test_garments_stored_set_corrupt_archive_with_matching_checksum(tmp_path: Path,
                                                                    damage: str) -> None:
    good = (dataset_dir() / set_name("towel")).read_bytes()
    if damage == "truncated":
        data = good[: len(good) // 2]
    elif damage == "flipped":  # inside the compressed positions: zlib's own check fails
        data = bytearray(good)
        data[len(data) // 2] ^= 0xFF
        data = bytes(data)
    elif damage == "not_zip":
        data = b"not a zip archive at all\n" * 10
    else:
        buffer = io.BytesIO()
        with np.load(io.BytesIO(good)) as arrays:
            np.savez_compressed(buffer, meta=arrays["meta"], counts=arrays["counts"])
        data = buffer.getvalue()
    path = _stored_copy(tmp_path, data)
    with pytest.raises(ConfigError) as caught:
        load_task_set(path)
    message = _one_line(caught)
    assert message.startswith(f"task set {path} is corrupt, its archive cannot be read")


def test_garments_stored_set_missing_file_or_checksums(tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as caught:
        load_task_set(tmp_path / "sets" / "nope.npz")
    assert _one_line(caught).startswith(f"task set {(tmp_path / 'sets' / 'nope.npz').resolve()} "
                                        "not found;")
    path = tmp_path / set_name("towel")
    shutil.copy(dataset_dir() / path.name, path)
    with pytest.raises(ConfigError) as caught:
        load_task_set(path)
    message = _one_line(caught)
    assert f"the checksum file {tmp_path / 'checksums.json'} is missing" in message
    assert "None" not in message
    (tmp_path / "checksums.json").write_text(json.dumps({"other.npz": "0" * 64}))
    with pytest.raises(ConfigError) as caught:
        load_task_set(path)
    assert f"no checksum for {path.name} in {tmp_path / 'checksums.json'}" in _one_line(caught)
    (tmp_path / "checksums.json").write_text("{not json")
    with pytest.raises(ConfigError, match="is not valid JSON"):
        load_task_set(path)
    assert len(load_task_set(path, verify=False)) == 50


def test_garments_initial_state_cache(tmp_path: Path) -> None:
    cache = InitialStateCache(tmp_path, salt="v1")
    task = make_task("towel", "train", 1)
    calls = []

    def compute(t):
        calls.append(t.task_id)
        return np.full((3, 3), 0.5)

    first = cache.get_or_compute(task, compute)
    second = cache.get_or_compute(task, compute)
    assert calls == [task.task_id] and np.array_equal(first, second)
    assert InitialStateCache(tmp_path, salt="v2").get(task) is None
