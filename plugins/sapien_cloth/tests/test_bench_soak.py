"""`garmentfw bench soak`: random primitives on SAPIEN, a resumable log, named replayable faults."""

from __future__ import annotations

import json

from garmentfw_sapien_cloth.bench.soak import EpisodeLine, Settings, summarize

from garmentfw.cli.main import main


def test_a_short_soak_resumes_where_it_stopped_and_replays_an_episode_exactly(tmp_path, capsys):
    out = tmp_path / "soak"
    common = ["bench", "soak", "--steps", "2", "--category", "long_sleeve", "--category", "towel",
              "--out", str(out), "--json"]
    assert main([*common, "--primitives", "2"]) == 0
    first = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert first["episodes"] == 1 and first["primitives"] == 2
    assert first["diverged"] == 0 and first["errors"] == 0
    assert main([*common, "--primitives", "4"]) == 0  # continues: only episode 1 runs
    second = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert second["episodes"] == 2 and second["primitives"] == 4
    assert set(second["categories"]) == {"long_sleeve", "towel"}
    logged = [json.loads(line) for line in (out / "soak.jsonl").read_text().splitlines()[1:]]
    assert [line["episode"] for line in logged] == [0, 1]
    assert main(["bench", "soak", "--steps", "2", "--category", "long_sleeve", "--category",
                 "towel", "--replay", "1"]) == 0
    replayed = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    same = {k: v for k, v in replayed.items() if k != "wall_s"}
    assert same == {k: v for k, v in logged[1].items() if k != "wall_s"}


def test_a_divergence_is_named_with_its_task_seed_and_replay_command():
    settings = Settings(seed=3, steps=10, categories=("pants",))
    lines = [EpisodeLine(0, "pants/train/hard/00000", "pants", 11, 10, "ok", "", 5.0),
             EpisodeLine(1, "pants/train/hard/00001", "pants", 12, 4, "diverged",
                         "diverged: cloth velocity 812 m/s", 2.0)]
    report = summarize(settings, lines)
    assert report["primitives"] == 14 and report["diverged"] == 1
    assert report["primitives_per_s"] == 2.0
    (fault,) = report["faults"]
    assert fault["task_id"] == "pants/train/hard/00001" and fault["policy_seed"] == 12
    assert fault["replay"] == "garmentfw bench soak --replay 1 --seed 3 --steps 10"
