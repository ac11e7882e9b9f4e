import json

import cv2
import pytest

from garmentfw.learning.plots import plot_training


def test_training_curves_are_drawn_from_the_log(tmp_path):
    rows = [{"env_steps": 10 * (i + 1), "coverage_initial": 0.4, "coverage_final": 0.5 + 0.01 * i,
             "epsilon": 0.5 ** (i / 10), **({"loss": 0.1 / (i + 1), "loss_coverage": 0.05} if i else {})}
            for i in range(30)]
    (tmp_path / "train_log.jsonl").write_text("\n".join(json.dumps(r) for r in rows))
    out = plot_training(tmp_path, tmp_path / "curves.png")
    image = cv2.imread(str(out))
    assert image is not None and image.shape[1] > 2 * image.shape[0]  # three panels side by side
    for i, row in enumerate(rows):
        row.update(holdout_ratio_coverage=1.2 - 0.02 * i, holdout_ratio_keypoint=1.0)
    (tmp_path / "train_log.jsonl").write_text("\n".join(json.dumps(r) for r in rows))
    wide = cv2.imread(str(plot_training(tmp_path, tmp_path / "heldout.png")))
    assert wide.shape[1] > 4 * wide.shape[0] and wide.shape[1] > image.shape[1]  # a fourth panel
    (tmp_path / "train_log.jsonl").write_text("")
    with pytest.raises(ValueError, match="no episode"):
        plot_training(tmp_path, tmp_path / "empty.png")


def test_runs_compare_as_one_curve_each_and_a_resumed_run_continues_its_curve(tmp_path):
    from garmentfw.learning.plots import main

    for name, start in (("a", 0), ("a_r1", 30), ("b", 0)):
        folder = tmp_path / name
        folder.mkdir()
        rows = [{"env_steps": 10 * (start + i + 1), "coverage_final": 0.5} for i in range(30)]
        (folder / "train_log.jsonl").write_text("\n".join(json.dumps(r) for r in rows))
    out = tmp_path / "compare.png"
    assert main(["--compare", f"A={tmp_path / 'a'},{tmp_path / 'a_r1'}", f"B={tmp_path / 'b'}",
                 str(out), "--window", "5"]) == 0
    image = cv2.imread(str(out))
    assert image is not None and image.shape[0] > 200
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "train_log.jsonl").write_text("")
    with pytest.raises(ValueError, match="fewer than two"):
        main(["--compare", f"C={tmp_path / 'empty'}", str(tmp_path / "x.png")])
