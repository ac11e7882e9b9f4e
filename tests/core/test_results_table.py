"""``garmentfw results``: R_CIK of a final state, a table row, the paper's column, bad input."""

import json

import pytest

from garmentfw.cli.main import main
from garmentfw.hooks import hookimpl
from garmentfw.report import Catalogue, RowSpec, r_cik, results_table
from garmentfw.report.catalogue import PaperNumbers
from garmentfw.report.results import row


def _run(folder, coverages, kinds=("fling", "pick_place")):
    finals = [{"coverage": c, "iou": 0.5, "kd_norm": 0.5, "kd": 0.2} for c in coverages]
    stat = {"mean": 0.5, "low": 0.4, "high": 0.6}
    folder.mkdir()
    (folder / "metrics.json").write_text(json.dumps({
        "episodes": [{"final": f, "primitives": list(kinds)} for f in finals],
        "final": {"coverage": stat, "iou": stat, "kd": stat}}))
    return folder


def test_r_cik_of_a_final_state_and_the_table_row(tmp_path):
    assert r_cik({"coverage": 1.0, "iou": 1.0, "kd_norm": 0.0}) == pytest.approx(0.6)
    assert r_cik({"coverage": 0.5, "iou": 0.25, "kd_norm": 3.0}) == pytest.approx(0.1 + 0.1 - 0.4)
    text = row("demo", _run(tmp_path / "demo", (0.4, 0.6)))
    assert text.startswith("| demo | 2 | 0.500 [0.400, 0.600]")
    assert "0.100 [0.080, 0.120]" in text  # R_CIK: 0.2 c + 0.2 - 0.2
    assert text.endswith("| 50 |")  # half the steps are flings


class PaperCatalogue:
    @hookimpl
    def garmentfw_report_catalogues(self):
        rows = {"flingbot": RowSpec("flingbot", "FlingBot", PaperNumbers(80.1, 60.9, 2.084))}
        return {"paper": Catalogue(name="paper", title="a paper", summary="", rows=rows)}


def test_the_paper_column_and_a_run_without_metrics(tmp_path, capsys):
    from garmentfw.hooks import manager

    manager.plugin_manager().register(PaperCatalogue(), name="gfw_tests_results_paper")
    run = _run(tmp_path / "fb", (0.5,), kinds=("fling",))
    lines = results_table([f"flingbot_cpu={run}", f"mine={run}"], paper=True, catalogue="paper").splitlines()
    assert lines[0].endswith("paper: Cov / IoU / KD |")
    assert lines[2].endswith("| 100 | 80.1 / 60.9 / 2.084 |") and lines[3].endswith("| 100 |  |")
    assert main(["results", f"x={tmp_path / 'missing'}"]) != 0
    assert "has no metrics.json" in capsys.readouterr().err


def test_a_success_rate_has_its_wilson_interval():
    from garmentfw.metrics.stats import proportion_interval

    assert proportion_interval(50, 50).low == pytest.approx(0.9287, abs=1e-4)
    assert proportion_interval(0, 50).high == pytest.approx(0.0713, abs=1e-4)
    half = proportion_interval(25, 50)
    assert half.mean == 0.5 and half.low == pytest.approx(1 - half.high)
    with pytest.raises(ValueError):
        proportion_interval(3, 2)
