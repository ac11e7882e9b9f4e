"""``garmentfw report`` with the paper's catalogue: its tables of tiny fake-simulator runs, fold rows, bad input.

The page in a real browser is checked with the core's catalogue (tests/report/test_report.py)."""

from __future__ import annotations

import csv
import io
import json
import shutil

import numpy as np
import pytest
from garmentfw_repro.catalogue import APSNET
from garmentfw_repro.classify import row_of
from garmentfw_repro.rows import ROWS

from garmentfw.cli.main import main
from garmentfw.config.recipes import compose_recipe
from garmentfw.hooks import hookimpl
from garmentfw.report import select_runs
from garmentfw.rollout.runner import run_recipe
from garmentfw.testing.runs import fake_eval_runs


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Three finished fake runs: random (recorded), scripted (not recorded), random seed 1 (recorded)."""
    return fake_eval_runs(tmp_path_factory.mktemp("runs"))


@pytest.fixture(scope="module")
def report(runs, tmp_path_factory):
    out = tmp_path_factory.mktemp("out") / "report"
    assert main(["report", f"random={runs['random']}", f"scripted={runs['scripted']}", "--out", str(out)]) == 0
    return out


def _csv(path):
    return {row["row"]: row for row in csv.DictReader(io.StringIO(path.read_text()))}


def test_a_rows_numbers_are_its_runs_metrics(report, runs):
    table = _csv(report / "table1.csv")
    for name in ("random", "scripted"):
        final = json.loads((runs[name] / "metrics.json").read_text())["final"]
        row = table[name]
        for column, key in (("coverage", "coverage"), ("iou", "iou"), ("kd_m", "kd")):
            for stat in ("mean", "low", "high"):
                assert float(row[f"{column}_{stat}"]) == final[key][stat]
        assert row["status"] == "finished" and row["run_dir"] == str(runs[name])
    markdown = (report / "tables.md").read_text()
    cov = json.loads((runs["random"] / "metrics.json").read_text())["final"]["coverage"]
    assert f"{100 * cov['mean']:.1f} [{100 * cov['low']:.1f}, {100 * cov['high']:.1f}]" in markdown
    assert table["apsnet"]["status"] == "not run" and "random" in _csv(report / "provenance.csv")
    assert "untrained (random actions)" in table["random"]["budget"]


def test_the_page_has_its_figure_strips_provenance_and_files(report):
    html = (report / "index.html").read_text()
    for name in ("figure6.png", "figure6.svg", "tables.md", "table1.csv", "table4.csv", "folding.csv",
                 "configs/random.yaml", "strips/random.png", "report.json"):
        assert (report / name).is_file(), name
    assert (report / "figure6.svg").read_text().lstrip().startswith("<?xml")
    assert "<script" not in html and "http://" not in html.replace("http://www.w3.org", "")
    assert "no recording: the run was made with recorder=none" in html  # scripted's strip
    assert 'id="run-random"' in html and "git revision" in html and "resolved config" in html
    assert not list(report.parent.glob(".report.tmp-*"))


def test_fold_rows_are_scored_against_the_gt_flat_runs_final_states(runs, tmp_path):
    from garmentfw.metrics import particle_distance
    from garmentfw.record import iter_episodes

    out = tmp_path / "report"
    assert main(["report", f"fold_long_sleeve_gt_flat={runs['random']}",
                 f"fold_long_sleeve_pipeline={runs['other']}", "--out", str(out), "--no-strips"]) == 0
    folds = _csv(out / "folding.csv")
    assert float(folds["fold_long_sleeve_gt_flat"]["distance_m_mean"]) == 0.0
    assert float(folds["fold_long_sleeve_gt_flat"]["success_mean"]) == 1.0
    targets = [e.steps[-1].after.state.particle_positions for e in iter_episodes(runs["random"], frames=False)]
    finals = [e.steps[-1].after.state.particle_positions for e in iter_episodes(runs["other"], frames=False)]
    expected = np.mean([particle_distance(a, b) for a, b in zip(finals, targets, strict=True)])
    assert float(folds["fold_long_sleeve_pipeline"]["distance_m_mean"]) == pytest.approx(expected)
    assert folds["fold_pants_pipeline"]["status"] == "not run"


def test_the_rows_of_a_category_compute_each_tasks_ideal_fold_once(runs, tmp_path, monkeypatch):
    from garmentfw.record import iter_episodes
    from garmentfw.report import folds

    calls, ideal_of_task = [], folds.ideal_of_task

    def counted(observation, task, folder):
        calls.append(task.task_id)
        return ideal_of_task(observation, task, folder)

    monkeypatch.setattr(folds, "ideal_of_task", counted)
    out = tmp_path / "report"
    assert main(["report", f"fold_long_sleeve_gt_flat={runs['random']}", f"fold_long_sleeve_pipeline={runs['random']}",
                 f"fold_long_sleeve_pipeline_gt={runs['random']}", "--out", str(out), "--no-strips"]) == 0
    tasks = [e.meta.task.task_id for e in iter_episodes(runs["random"], frames=False)]
    assert sorted(calls) == sorted(set(tasks)) and len(calls) >= 1


def test_a_run_fills_the_row_its_config_describes():
    def config(policy, category="long_sleeve", **task):
        return {"policy": policy, "task": {"category": category, **task}}

    aps = {"name": "apsnet", "alpha": 0.2, "beta": 0.4, "primitives": ["fling", "pick_place"]}
    assert row_of(config(aps)) == "apsnet" and row_of(config(aps, "pants")) == "apsnet_pants"
    assert row_of(config({**aps, "alpha": 0.4, "beta": 0.2})) == "a04_b02"
    assert row_of(config({**aps, "alpha": 1 / 3, "beta": 2 / 3})) == "apsnet_no_kpr"
    assert row_of(config({**aps, "alpha": 1 / 3, "beta": 0.0})) == "apsnet_no_iou"
    assert row_of(config({**aps, "aom": False})) == "apsnet_no_aom"
    assert row_of(config({**aps, "primitives": ["pick_place"]})) == "pp"
    assert row_of(config({"name": "flingbot"})) == "flingbot"
    assert row_of(config({"name": "flingbot"}, "skirt")) is None  # no such row
    assert row_of(config({**aps, "alpha": 0.3})) is None
    fold = {"name": "unfold_fold", "max_unfold_steps": 0, "keypoints": None}
    assert row_of(config(fold, "skirt", flat=True)) == "fold_skirt_gt_flat"
    detected = {**fold, "keypoints": {"name": "deeplab", "checkpoint": "cpu"}, "max_unfold_steps": 10}
    assert row_of(config(detected, "pants")) == "fold_pants_pipeline"
    assert set(ROWS) >= {"apsnet", "a02_b04", "fold_long_sleeve_pipeline"}


def test_a_sweep_directory_gives_each_run_its_row_and_the_first_run_wins(runs, tmp_path):
    from garmentfw.errors import ConfigError

    sweep = tmp_path / "sweep"
    sweep.mkdir()
    (sweep / "multirun.yaml").write_text("hydra: {}\n")
    for number, source in enumerate((runs["random"], runs["other"], runs["scripted"])):
        copy = sweep / f"{number}_job"
        shutil.copytree(source, copy)
        text = (copy / "config.yaml").read_text().replace("task:\n  name: fake", "task:\n  category: long_sleeve\n  name: fake")
        (copy / "config.yaml").write_text(text)
    (sweep / ".submitit").mkdir()  # a launcher's own folder is no run
    selection = select_runs([str(sweep)], catalogue=APSNET)
    assert {k: p.path.name for k, p in selection.runs.items()} == {"random": "0_job", "scripted": "2_job"}
    assert [p.name for p, _ in selection.skipped] == ["1_job"]
    named = select_runs([str(sweep), f"random={runs['other']}"], catalogue=APSNET)
    assert named.runs["random"].path == runs["other"] and named.runs["random"].named
    (sweep / "2_job" / "run.json").write_text(json.dumps({"status": "failed", "error": "boom"}))
    with pytest.raises(ConfigError, match="not finished"):
        select_runs([str(sweep)], catalogue=APSNET)
    failed = select_runs([str(sweep)], allow_missing=True, catalogue=APSNET)
    assert "scripted" not in failed.runs and failed.missing["scripted"].path.name == "2_job"


@pytest.mark.parametrize(("args", "message"), [
    (["random={missing}"], "no such folder"),
    (["nope={run}"], "unknown row 'nope'"),
    (["{missing}"], "does not exist"),
    (["random={empty}"], "no metrics.json"),
    (["random={running}"], "not finished (run.json status: running)"),
    (["random={run}", "random={run}"], "named twice"),
    (["{run}"], "cannot tell which row"),  # a fake towel run: no task.category
])
def test_bad_input_fails_in_one_line_and_writes_nothing(runs, tmp_path, capsys, args, message):
    empty, running = tmp_path / "empty", tmp_path / "running"
    empty.mkdir()
    shutil.copytree(runs["scripted"], running)
    (running / "run.json").write_text(json.dumps({"status": "running"}))
    names = {"missing": tmp_path / "missing", "run": runs["random"], "empty": empty, "running": running}
    out = tmp_path / "out"
    assert main(["report", *(a.format(**names) for a in args), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not out.exists() and not list(tmp_path.glob(".out*"))


def test_missing_rows_with_allow_missing_and_an_earlier_report_replaced(runs, tmp_path, capsys):
    out = tmp_path / "out"
    args = ["report", f"random={runs['random']}", f"apsnet_skirt={tmp_path / 'later'}", "--out", str(out),
            "--no-strips"]
    assert main(args) == 2 and not out.exists()
    assert main([*args, "--allow-missing"]) == 0
    table2 = _csv(out / "table2.csv")
    assert table2["apsnet_skirt"]["status"].startswith("not run (no such folder")
    assert table2["apsnet_pants"]["status"] == "not run"
    (out / "stale.txt").write_text("from the earlier report")
    assert main([*args, "--allow-missing"]) == 0 and not (out / "stale.txt").exists()
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    capsys.readouterr()
    assert main(["report", f"random={runs['random']}", "--out", str(other)]) == 2
    assert "holds something other than a garmentfw report" in capsys.readouterr().err
    assert (other / "notes.txt").read_text() == "mine"


class EdgeFolder:
    """Folds a fake towel's left edge onto its right edge (a test folder)."""

    def plan(self, observation, keypoints_world, category):
        from garmentfw.folding import require_keypoints
        from garmentfw.types import PrimitiveAction, PrimitiveKind

        names = ("top_left", "bottom_left", "top_right", "bottom_right")
        tl, bl, tr, br = require_keypoints(keypoints_world, names, category)
        return [PrimitiveAction(kind=PrimitiveKind.FOLD_STEP, picks_world=np.stack([tl, bl]),
                                places_world=np.stack([tr, br]), info={"step": "left_onto_right"})]


class EdgeFolderPlugin:
    @hookimpl
    def garmentfw_register_folders(self):
        from garmentfw.registry import ComponentFactory

        return {"edges": ComponentFactory(target=EdgeFolder, summary="towel left edge onto right")}


def test_simulated_fold_targets_are_fold_evals_own(tmp_path):
    from garmentfw import registry
    from garmentfw.folding.evaluation import evaluate_folds
    from garmentfw.hooks import manager

    manager.plugin_manager().register(EdgeFolderPlugin(), name="gfw_tests_report_edges")
    registry.reset()
    run = tmp_path / "fold"
    run_recipe(compose_recipe("unfold_fold", [
        "sim=fake", "task=fake", "episodes=2", "num_workers=1", "recorder=mcap", "policy.category=towel",
        "policy@policy.unfold=random", "policy.folder={name: edges}", "policy.max_unfold_steps=1"]), run)
    out = tmp_path / "report"
    assert main(["report", f"fold_skirt_pipeline={run}", "--out", str(out), "--fold-targets", "simulate"]) == 0
    row = _csv(out / "folding.csv")["fold_skirt_pipeline"]
    (expected,) = evaluate_folds([f"x={run}"])
    assert float(row["distance_m_mean"]) == expected.distance_m.mean and int(row["episodes"]) == 2
    assert (out / "strips" / "fold_skirt_pipeline.png").is_file()  # its median fold, last steps
