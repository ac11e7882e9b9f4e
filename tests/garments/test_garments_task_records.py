"""Typed task records: split, difficulty and crumpling, and their stored forms.

Recordings and initial-state cache keys hold the forms they held before the records existed
(string values, a flat ``key -> float`` crumple mapping): old recordings read into the records,
new ones are the same JSON, cached states keep their keys.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from omegaconf import OmegaConf
from omegaconf.errors import ValidationError

from garmentfw.cli.main import main
from garmentfw.record import read_episode
from garmentfw.record import sink as sink_module
from garmentfw.record.sink import McapSink, task_to_json
from garmentfw.tasks import (
    GeneratedTasksConfig,
    StoredTasksConfig,
    make_task,
    task_key,
)
from garmentfw.testing.fake_sim import FakeTaskSampler
from garmentfw.types import (
    CrumpleDrag,
    CrumpleDrop,
    Difficulty,
    EpisodeMeta,
    Split,
    TaskSpec,
    crumple_from_mapping,
    crumple_to_mapping,
)

# The task JSON that recordings held before the typed records (written by that task_to_json).
LEGACY_HARD = (
    '{"task_id":"towel/test/hard/00003","seed":2840768841885301337,"garment":{"category":"towel",'
    '"shape_id":"towel/test/00003","params":{"width":0.7014020758864765,"height":0.441211017731472},'
    '"split":"test","resolution_m":0.02},"difficulty":"hard","mass_kg":1.1606627812953199,'
    '"stiffness":0.9497195669407293,"crumple":{"lift_particle":515.0,'
    '"translate_x_m":0.04939690274172381,"translate_y_m":0.14874080199175663,'
    '"rotation_rad":2.4069566459378198,"drop_height_m":0.9945791988185174}}'
)
LEGACY_EASY = (
    '{"task_id":"towel/test/easy/00003","seed":791236015481708943,"garment":{"category":"towel",'
    '"shape_id":"towel/test/00003","params":{"width":0.7014020758864765,"height":0.441211017731472},'
    '"split":"test","resolution_m":0.02},"difficulty":"easy","mass_kg":1.9942250203314946,'
    '"stiffness":0.9060353166546974,"crumple":{"lift_particle":460.0,'
    '"translate_x_m":-0.00979631832219338,"translate_y_m":-0.040108108914692325,'
    '"rotation_rad":-0.2701229840677211,"drop_height_m":0.10071308791124604,'
    '"drag_x_m":0.0769089677450218,"drag_y_m":0.01964463935746028}}'
)
LEGACY_FAKE = (
    '{"task_id":"fake/0002","seed":2,"garment":{"category":"towel","shape_id":"fake/towel/0002",'
    '"params":{},"split":"train","resolution_m":0.02},"difficulty":"hard","mass_kg":0.5,'
    '"stiffness":0.9,"crumple":{}}'
)
# Their initial-state cache keys (salts "v1", "v1", "") before the typed records.
LEGACY_KEYS = (("v1", "28a494d3f7827e8bcf819dcbc3557727"), ("v1", "ba8320d5837ac002b951a88d60f3dcf9"),
               ("", "fd049f5628891f7270f00ba2762228e7"))


def _tasks() -> list[TaskSpec]:
    return [make_task("towel", Split.TEST, 3), make_task("towel", Split.TEST, 3,
                                                         difficulty=Difficulty.EASY),
            FakeTaskSampler()[2]]


def _recorded(task: TaskSpec, directory: Path) -> TaskSpec:
    sink = McapSink()
    sink.open(EpisodeMeta(episode_id="e", task=task, seed=0), directory)
    return read_episode(sink.close()).meta.task


def test_garments_task_records_typed() -> None:
    hard, easy, fake = _tasks()
    assert hard.crumple == CrumpleDrop(
        lift_particle=515, drop_height_m=0.9945791988185174, rotation_rad=2.4069566459378198,
        translate_x_m=0.04939690274172381, translate_y_m=0.14874080199175663)
    assert easy.crumple == CrumpleDrag(
        lift_particle=460, lift_m=0.10071308791124604, drag_x_m=0.0769089677450218,
        drag_y_m=0.01964463935746028, rotation_rad=-0.2701229840677211,
        translate_x_m=-0.00979631832219338, translate_y_m=-0.040108108914692325)
    assert fake.crumple is None
    assert (hard.garment.split, hard.difficulty, easy.difficulty) == (
        Split.TEST, Difficulty.HARD, Difficulty.EASY)


def test_garments_task_records_new_recordings_hold_the_old_json(tmp_path: Path) -> None:
    for task, legacy in zip(_tasks(), (LEGACY_HARD, LEGACY_EASY, LEGACY_FAKE), strict=True):
        assert json.loads(task_to_json(task)) == json.loads(legacy)
        back = _recorded(task, tmp_path / task.task_id.replace("/", "_"))
        assert back == task and type(back.crumple) is type(task.crumple)
        assert back.garment.split is task.garment.split and back.difficulty is task.difficulty


def test_garments_task_records_old_recordings_read(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """A file whose task JSON an older recorder wrote reads back into the typed records."""
    for task, legacy in zip(_tasks(), (LEGACY_HARD, LEGACY_EASY, LEGACY_FAKE), strict=True):
        monkeypatch.setattr(sink_module, "task_to_json", lambda _task, text=legacy: text)
        assert _recorded(task, tmp_path / task.task_id.replace("/", "_")) == task


def test_garments_task_records_cache_keys_unchanged() -> None:
    """States cached before the typed records are found again."""
    for task, (salt, key) in zip(_tasks(), LEGACY_KEYS, strict=True):
        assert task_key(task, salt=salt) == key


def test_garments_task_records_crumple_mapping_round_trip() -> None:
    drop = CrumpleDrop(lift_particle=7, drop_height_m=1.2, rotation_rad=-0.5, translate_x_m=0.1)
    drag = CrumpleDrag(lift_particle=3, lift_m=0.1, drag_x_m=0.05, drag_y_m=-0.02)
    assert crumple_to_mapping(drag)["drop_height_m"] == 0.1  # the easy lift's stored key
    assert "lift_m" not in crumple_to_mapping(drag)
    assert crumple_from_mapping(Difficulty.HARD, crumple_to_mapping(drop)) == drop
    assert crumple_from_mapping("easy", crumple_to_mapping(drag)) == drag
    assert crumple_to_mapping(None) == {} and crumple_from_mapping("hard", {}) is None
    # a stored mapping missing optional keys takes the record's defaults
    assert crumple_from_mapping("hard", {"lift_particle": 4.0, "drop_height_m": 0.9}) == (
        CrumpleDrop(lift_particle=4, drop_height_m=0.9))
    with pytest.raises(ValueError, match="medium"):
        crumple_from_mapping("medium", {"lift_particle": 1.0})


def test_garments_task_records_configs_take_recipe_values() -> None:
    """Recipes write the enums' values; a wrong one is refused naming the allowed ones."""
    merged = OmegaConf.merge(OmegaConf.structured(GeneratedTasksConfig),
                             {"split": "test", "difficulty": "easy"})
    config = OmegaConf.to_object(merged)
    assert isinstance(config, GeneratedTasksConfig)
    assert (config.split, config.difficulty) == (Split.TEST, Difficulty.EASY)
    stored = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(StoredTasksConfig),
                                                 {"difficulty": "hard"}))
    assert isinstance(stored, StoredTasksConfig) and stored.difficulty is Difficulty.HARD
    with pytest.raises(ValidationError, match=r"expected one of \[TRAIN, TEST\]"):
        OmegaConf.merge(OmegaConf.structured(GeneratedTasksConfig), {"split": "tset"})


@pytest.mark.parametrize(("override", "expected"), [
    ("task.split=tset", "task.split = 'tset' is not one of train, test (in the override "
                        "task.split=tset)"),
    ("task.difficulty=medium", "task.difficulty = 'medium' is not one of hard, easy (in the "
                               "override task.difficulty=medium)"),
])
def test_garments_task_records_wrong_value_fails_in_one_line(
        override: str, expected: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.delenv("GARMENTFW_RECIPES", raising=False)
    monkeypatch.chdir(tmp_path)
    code = main(["run", "sim=fake", "task=crumpled", "policy=random", "reward=none",
                 "recorder=none", "episodes=1", override, f"hydra.run.dir={tmp_path}/run"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and lines == [f"garmentfw: error: {expected}"]
    assert not (tmp_path / "run").exists()
