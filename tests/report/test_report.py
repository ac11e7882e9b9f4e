"""``garmentfw report`` with the core's catalogue (a row per run): the page in a real browser, its
numbers, rows read from configs, a registered catalogue taking over, bad input."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pytest

from garmentfw.cli.main import main
from garmentfw.hooks import hookimpl
from garmentfw.report import RUNS, Catalogue, RowSpec, TableSpec, catalogue_named, select_runs
from garmentfw.report.catalogue import PaperNumbers
from garmentfw.testing.runs import fake_eval_runs

CHROMIUM, CHROMEDRIVER = Path("/usr/bin/chromium"), Path("/usr/bin/chromedriver")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """:func:`garmentfw.testing.runs.fake_eval_runs`: ``random``, ``scripted``, ``other``."""
    return fake_eval_runs(tmp_path_factory.mktemp("runs"))


@pytest.fixture(scope="module")
def report(runs, tmp_path_factory):
    """The page of the three runs with the core's catalogue; ``other`` named ``seed1``."""
    out = tmp_path_factory.mktemp("out") / "report"
    assert main(["report", str(runs["random"]), str(runs["scripted"]), f"seed1={runs['other']}",
                 "--catalogue", "runs", "--out", str(out)]) == 0
    return out


def _csv(path):
    return {row["row"]: row for row in csv.DictReader(io.StringIO(path.read_text()))}


def _browser():
    webdriver = pytest.importorskip("selenium.webdriver")
    if not (CHROMIUM.is_file() and CHROMEDRIVER.is_file()):
        pytest.skip("needs Debian chromium and chromedriver at /usr/bin")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1000",
                     "--hide-scrollbars"):
        options.add_argument(argument)
    options.binary_location = str(CHROMIUM)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})  # else get_log sees nothing
    return webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)


def _severe(driver, page):
    driver.get(page.resolve().as_uri())
    driver.execute_script("return document.readyState")
    return [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]


def test_the_page_opens_in_chromium_without_errors_and_shows_the_table(report):
    from PIL import Image
    from selenium.webdriver.common.by import By

    driver = _browser()
    try:
        assert _severe(driver, report / "index.html") == []
        table = driver.find_element(By.ID, "runs-table")
        assert "random" in table.text and "scripted" in table.text and "seed1" in table.text
        driver.execute_script("arguments[0].scrollIntoView({block: 'start'});", table)
        left, top, width, height, ratio = driver.execute_script(
            "const r = arguments[0].getBoundingClientRect();"
            "return [r.left, r.top, r.width, r.height, window.devicePixelRatio];", table)
        shot = np.asarray(Image.open(io.BytesIO(driver.get_screenshot_as_png())).convert("L"))
    finally:
        driver.quit()
    x0, y0 = round(left * ratio), round(top * ratio)
    x1, y1 = round((left + width) * ratio), round((top + height) * ratio)
    assert 0 <= x0 < x1 <= shot.shape[1] and 0 <= y0 < y1 <= shot.shape[0]  # the whole table is in view
    assert width > 400 and height > 40
    crop = shot[y0:y1, x0:x1]
    dark = (crop < 100).mean()
    assert crop.std() > 20 and 0.01 < dark < 0.5, (crop.std(), dark)  # text on a light page, not blank


def test_the_browser_check_does_catch_a_broken_page(tmp_path):
    page = tmp_path / "broken.html"
    page.write_text("<!DOCTYPE html><html><body><table><tr><td>x</td></tr></table>"
                    "<img src='missing.png'><script>notDefined();</script></body></html>")
    driver = _browser()
    try:
        messages = " ".join(e["message"] for e in _severe(driver, page))
    finally:
        driver.quit()
    assert "notDefined" in messages and "missing.png" in messages


def test_every_run_is_a_row_with_its_own_numbers_and_no_published_columns(report, runs):
    table = _csv(report / "runs.csv")
    assert list(table) == ["random", "scripted", "seed1"]  # the order given; rows named by their policy
    for name, run in (("random", "random"), ("scripted", "scripted"), ("seed1", "other")):
        final = json.loads((runs[run] / "metrics.json").read_text())["final"]
        for column, key in (("coverage", "coverage"), ("iou", "iou"), ("kd_m", "kd")):
            for stat in ("mean", "low", "high"):
                assert float(table[name][f"{column}_{stat}"]) == final[key][stat]
    markdown = (report / "tables.md").read_text()
    assert "paper" not in markdown.split("### Runs")[1].split("\n\n")[2].split("\n")[0]  # the header row
    assert "# garmentfw report" in markdown and "no published numbers" in markdown
    assert json.loads((report / "report.json").read_text())["catalogue"] == "runs"
    for name in ("figure6.png", "strips/random.png", "strips/seed1.png", "configs/scripted.yaml"):
        assert (report / name).is_file(), name
    html = (report / "index.html").read_text()
    assert "<script" not in html and 'id="run-seed1"' in html and "Figure 6" not in html


def test_a_second_run_of_a_policy_is_skipped_unless_named(runs):
    selection = select_runs([str(runs["random"]), str(runs["other"])], catalogue=RUNS)
    assert list(selection.runs) == ["random"] and [p for p, _ in selection.skipped] == [runs["other"]]


class OneRowCatalogue:
    @hookimpl
    def garmentfw_report_catalogues(self):
        rows = MappingProxyType({"base": RowSpec("base", "the baseline", PaperNumbers(50.0, 40.0, 1.0))})
        return {"mine": Catalogue(name="mine", title="My paper", summary="Ours beside my paper.", rows=rows,
                                  tables=(TableSpec("t1", "Table 1", "mine", (("base", ("base",)),)),),
                                  row_of=lambda config: "base", reference_env_steps=1000)}


def test_a_registered_catalogue_is_the_default_and_lays_the_page_out(runs, tmp_path, capsys):
    from garmentfw.hooks import manager

    plugins = manager.plugin_manager()
    others = [name for name, _ in plugins.list_name_plugin()
              if plugins.get_plugin(name) is not None
              and hasattr(plugins.get_plugin(name), "garmentfw_report_catalogues")]
    blocked = [(name, plugins.unregister(name=name)) for name in others]
    plugins.register(OneRowCatalogue(), name="gfw_tests_report_catalogue")
    try:
        assert catalogue_named().name == "mine" and catalogue_named("runs") is RUNS
        out = tmp_path / "mine"
        assert main(["report", str(runs["random"]), "--out", str(out), "--no-strips"]) == 0
        row = _csv(out / "t1.csv")["base"]
        assert row["run_dir"] == str(runs["random"]) and float(row["paper_coverage_pct"]) == 50.0
        assert "| the baseline |" in (out / "tables.md").read_text()
        capsys.readouterr()
        assert main(["report", f"nope={runs['random']}", "--out", str(tmp_path / "x")]) == 2
        assert "unknown row 'nope'; give NAME=RUN_DIR with NAME one of: base" in capsys.readouterr().err
    finally:
        plugins.unregister(name="gfw_tests_report_catalogue")
        for name, plugin in blocked:
            plugins.register(plugin, name=name)


@pytest.mark.parametrize(("args", "message"), [
    (["--catalogue", "nope", "{run}"], "--catalogue 'nope': known catalogues:"),
    (["--catalogue", "runs", "a b={run}"], "unknown row 'a b'"),
    (["--catalogue", "runs", "x={run}", "x={run}"], "named twice"),
    (["--catalogue", "runs", "{missing}"], "does not exist"),
])
def test_bad_input_fails_in_one_line_and_writes_nothing(runs, tmp_path, capsys, args, message):
    names = {"missing": tmp_path / "missing", "run": runs["random"]}
    out = tmp_path / "out"
    assert main(["report", *(a.format(**names) for a in args), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not out.exists() and not list(tmp_path.glob(".out*"))
