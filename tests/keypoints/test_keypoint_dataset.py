"""``garmentfw keypoints dataset``: labelled observations of recorded runs, written whole."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.camera import world_to_pixel
from garmentfw.cli.main import main
from garmentfw.config.recipes import compose_recipe
from garmentfw.errors import ConfigError
from garmentfw.keypoints import build_keypoint_dataset, keypoint_names, load_keypoint_dataset
from garmentfw.record import iter_episodes
from garmentfw.rollout.runner import run_recipe
from garmentfw.types import GarmentCategory


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    folder = tmp_path_factory.mktemp("kp") / "scripted"
    run_recipe(compose_recipe("config", ["sim=fake", "task=fake", "policy=scripted", "episodes=2",
                                         "max_steps=3", "num_workers=1", "snapshots=false"]),
               folder)
    return folder


def test_the_labels_are_the_privileged_keypoints_in_pixels(recorded, tmp_path):
    from garmentfw.metrics import coverage

    counts = build_keypoint_dataset([recorded], tmp_path / "ds", min_coverage=0.0)
    episodes = list(iter_episodes(recorded, frames=False))
    seen = [(s.before if i < 0 else s.after, i) for e in episodes
            for s, i in [(e.steps[0], -1), *((s, s.index) for s in e.steps)]]  # initial, then each step
    assert counts == {"towel": len(seen)} == {"towel": 2 + 2 * 3}
    data = load_keypoint_dataset(tmp_path / "ds" / "towel.npz")
    assert data.category is GarmentCategory.TOWEL and data.names == keypoint_names(GarmentCategory.TOWEL)
    assert data.rgb.shape == (len(seen), 128, 128, 3) and data.mask.dtype == bool
    assert list(data.step_index) == [i for _, i in seen]
    for k in (0, 1):
        obs = seen[k][0]
        expected = world_to_pixel(obs.camera, np.stack([obs.state.keypoints[n] for n in data.names]))
        assert np.allclose(data.keypoints_px[k], expected, atol=1e-4)
    initial = episodes[0].steps[0].before
    assert data.coverage[0] == pytest.approx(coverage(initial.mask, initial.camera,
                                                      initial.target.flat_area_m2))
    assert list(data.coverage[1:4]) == pytest.approx([s.metrics["coverage"] for s in episodes[0].steps])
    assert not list((tmp_path / "ds").glob("*partial*"))


def test_a_threshold_nothing_passes_and_a_corrupt_file_fail_in_one_line(recorded, tmp_path, capsys):
    assert main(["keypoints", "dataset", str(recorded), str(tmp_path / "none"),
                 "--min-coverage", "1.0"]) != 0
    err = capsys.readouterr().err
    assert "has coverage above 1.0" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "none").exists()
    bad = tmp_path / "long_sleeve.npz"
    bad.write_bytes(b"PK\x03\x04 not really")
    with pytest.raises(ConfigError, match="not a keypoint dataset"):
        load_keypoint_dataset(bad)
