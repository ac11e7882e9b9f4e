"""The held-out comparison of input variants, on episodes recorded on the fake simulator."""

from __future__ import annotations

import numpy as np
from garmentfw_apsnet.heldout import heldout_errors, input_variants, split_by_episode

from garmentfw.config.recipes import compose_recipe
from garmentfw.learning import load_offline
from garmentfw.rollout.runner import run_recipe
from garmentfw.spatial import transform_set


def _recorded(tmp_path, episodes, max_steps):
    """The transitions of ``episodes`` random episodes recorded on the fake simulator."""
    run_recipe(compose_recipe("config", ["sim=fake", "task=fake", "policy=random", f"episodes={episodes}",
                                         f"max_steps={max_steps}", "num_workers=1", "snapshots=false"]),
               tmp_path / "random")
    return load_offline([tmp_path / "random"], transform_set("apsnet")).transitions


def test_held_out_errors_of_each_variant_on_recorded_episodes(tmp_path):
    transitions = _recorded(tmp_path, 4, 3)
    train, held = split_by_episode([transitions], holdout=4)
    assert held and {t.episode_id for t in held} == {"episode_0003"}  # the 4th of 4 held out
    assert len(train) + len(held) == len(transitions)
    assert {t.episode_id for t in held}.isdisjoint({t.episode_id for t in train})
    result = heldout_errors(input_variants([transitions]), updates=4, batch_size=4, every=2,
                            holdout=4, seed=0)
    assert result["encoders"] == ["coverage", "iou", "keypoint"]
    for curve in result["variants"].values():
        assert [p["updates"] for p in curve] == [2, 4]
        assert all(np.isfinite(p["mse"]).all() and min(p["mse"]) >= 0 for p in curve)
    assert set(result["variants"]) == set(result["predict_mean"]) == {"rgbd", "rgbd+coordinates"}
    assert result["predict_mean"]["rgbd"] == result["predict_mean"]["rgbd+coordinates"]


def test_learners_on_growing_shares_of_the_training_episodes_share_the_held_out_set(tmp_path):
    from garmentfw_apsnet.configuration import APSNetConfig
    from garmentfw_apsnet.heldout import size_errors

    transitions = _recorded(tmp_path, 8, 2)
    train, held = split_by_episode([transitions], holdout=4)
    result = size_errors([transitions], [0.5, 1], APSNetConfig(preset="cpu"), updates=2, batch_size=4,
                         every=2, holdout=4, seed=0)
    counts = list(result["train"].values())
    assert counts == sorted(counts) and counts[-1] == len(train) and 0 < counts[0] < len(train)
    assert result["held_out"] == len(held)
    assert set(result["variants"]) == set(result["predict_mean"]) == set(result["train"])
    assert all(np.isfinite(c[-1]["mse"]).all() for c in result["variants"].values())


def test_a_missing_data_folder_is_one_line_and_exit_2(tmp_path):
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "garmentfw_apsnet.heldout", str(tmp_path / "none"),
                           "--compare", "size", "--goal"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [done.stderr.strip()]
    assert "no such file or directory" in done.stderr and "Traceback" not in done.stderr
