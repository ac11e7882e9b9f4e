"""The frame strip drawn from an MCAP file, and the record benchmark's report."""

from __future__ import annotations

import json

import matplotlib.image
import numpy as np
import pytest

from garmentfw.cli.main import main
from garmentfw.errors import RecordingError
from garmentfw.record.sink import McapSink
from garmentfw.record.strip import render_strip
from garmentfw.testing.episodes import demo_episode


def test_strip_is_drawn_from_the_file(tmp_path, capsys):
    episode = demo_episode(steps=3, seed=2)
    sink = McapSink()
    sink.open(episode.meta, tmp_path)
    for step in episode.steps:
        sink.write(step)
    path = sink.close()
    assert main(["inspect", str(path), "--strip", str(tmp_path / "strip.png")]) == 0
    assert "wrote" in capsys.readouterr().out
    image = matplotlib.image.imread(tmp_path / "strip.png")
    assert image.shape[1] > image.shape[0] > 400  # 4 columns, 3 rows
    cloth = np.all(np.abs(image[..., :3] - np.array([200, 60, 50]) / 255) < 0.02, axis=-1)
    assert cloth.sum() > 500  # the recorded garment pixels are in it
    assert main(["inspect", str(path), "--strip", str(tmp_path / "last.png"), "--strip-last",
                 "--strip-steps", "1"]) == 0
    last = matplotlib.image.imread(tmp_path / "last.png")
    assert last.shape[1] < image.shape[1] / 1.5  # 2 columns: the last step and the final state

    empty = tmp_path / "empty"
    sink = McapSink()
    sink.open(episode.meta, empty)
    with pytest.raises(RecordingError, match="no complete step"):
        render_strip(sink.close(), tmp_path / "none.png")


def test_bench_record_reports_both_ratios(capsys, monkeypatch):
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    argv = ["bench", "record", "--json", "--episodes", "1", "--steps", "2", "--repeats", "1"]
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert report["sim"] == "fake"
    assert report["frames"] == 2  # read from the two datasets written: one frame per step
    assert 0 < report["record_overhead"] < 1  # the recorder costs something, less than the episode
    assert 0.2 < report["export_vs_lerobot"] < 5  # both wrote the same frames in comparable time
    assert report["export_s"] > 0 and report["lerobot_s"] > 0
