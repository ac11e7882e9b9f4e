"""The ``repro`` group and ``repro_sweep`` recipe: every row composes to the docs' own command, fills its row, and the sweep runs.

The sweep is run on the fake simulator (2 stored long-sleeve tasks, 2 steps) with the joblib
launcher and with submitit's local launcher, changing only the launcher override, and the
report is built from the sweep directory alone.
"""

from __future__ import annotations

import csv
import io
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from garmentfw_repro.classify import row_of
from omegaconf import OmegaConf

from garmentfw.config.recipes import compose_recipe

RECIPES = Path(__file__).resolve().parents[1] / "garmentfw_repro" / "recipes"
SWEEP = RECIPES / "repro_sweep.yaml"
DETECTED = "policy.keypoints={name: deeplab, checkpoint: cpu}"
THIRD = "0.3333333333333333"

DOCS = {  # row -> the recipe and overrides docs/baselines.md, apsnet.md and folding.md give for it
    **{m: ("eval", [f"policy={m}_cpu", "recorder=mcap"])
       for m in ("apsnet", "pp", "sfling", "flingbot", "cloth_funnels")},
    "random": ("eval", ["policy=random", "recorder=mcap"]),
    "scripted": ("eval", ["policy=scripted", "recorder=mcap"]),
    "apsnet_no_kpr": ("eval", ["policy=apsnet_cpu", f"policy.alpha={THIRD}", "policy.beta=0.6666666666666667"]),
    "apsnet_no_iou": ("eval", ["policy=apsnet_cpu", f"policy.alpha={THIRD}", "policy.beta=0"]),
    "apsnet_no_aom": ("eval", ["policy=apsnet_no_aom", "policy.checkpoint=cpu"]),
    **{cell: ("eval", [f"+weights={cell}"]) for cell in ("a02_b02", "a04_b02", "a04_b04", "a06_b02")},
    "apsnet_pants": ("eval", ["task.category=pants"]),
    "apsnet_skirt": ("eval", ["task.category=skirt"]),
    **{f"fold_{c}_gt_flat": ("unfold_fold", [f"task.category={c}", "task.flat=true", "policy.max_unfold_steps=0"])
       for c in ("long_sleeve", "pants", "skirt")},
    **{f"fold_{c}_detected_flat": ("unfold_fold", [f"task.category={c}", "task.flat=true",
                                                    "policy.max_unfold_steps=0", DETECTED])
       for c in ("long_sleeve", "pants", "skirt")},
    **{f"fold_{c}_pipeline": ("unfold_fold", [f"task.category={c}", DETECTED]) for c in ("long_sleeve", "pants", "skirt")},
}
DOCS.update({f"{row}_pickers": (recipe, [*overrides, "sim.rig=pickers"])
             for row, (recipe, overrides) in list(DOCS.items()) if row.startswith("fold_")})


def _plain(cfg):
    return OmegaConf.to_container(cfg, resolve=True)


def test_the_sweep_names_every_row_option_once():
    swept = yaml.safe_load(SWEEP.read_text())["hydra"]["sweeper"]["params"]["+repro"]
    names = [n.strip() for n in swept.split(",")]
    options = sorted(p.stem for p in (RECIPES / "repro").glob("*.yaml"))
    assert sorted(names) == options == sorted(DOCS) and len(set(names)) == len(names)


@pytest.mark.parametrize("row", sorted(DOCS))
def test_each_row_is_the_docs_command_and_fills_its_row(row):
    recipe, overrides = DOCS[row]
    mine = _plain(compose_recipe(str(SWEEP), [f"+repro={row}"]))
    assert mine == _plain(compose_recipe(recipe, overrides))
    assert row_of(mine) == row


def _sweep(tmp_path: Path, launcher: str) -> Path:
    out = tmp_path / launcher
    command = [sys.executable, "-m", "garmentfw.cli.main", "run", "-m", "--recipe", str(SWEEP),
               "+repro=random,scripted", "sim=fake", "episodes=2", "max_steps=2", "num_workers=1",
               f"hydra/launcher={launcher}", f"hydra.sweep.dir={out}"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr[:3000] + "\n...\n" + done.stderr[-2000:]
    return out


@pytest.mark.parametrize("launcher", ["joblib", "submitit_here"])
def test_the_sweep_runs_with_either_launcher_and_the_report_reads_it(tmp_path, launcher):
    from garmentfw.cli.main import main

    sweep = _sweep(tmp_path, launcher)
    assert (sweep / "multirun.yaml").is_file()
    assert sorted(p.name for p in sweep.glob("[0-9]*")) == ["0_random", "1_scripted"]
    out = tmp_path / "report"
    assert main(["report", str(sweep), "--out", str(out)]) == 0
    rows = {r["row"]: r for r in csv.DictReader(io.StringIO((out / "table1.csv").read_text()))}
    assert rows["random"]["run_dir"] == str(sweep / "0_random") and rows["scripted"]["status"] == "finished"
    assert (out / "strips" / "random.png").is_file() and (out / "strips" / "scripted.png").is_file()
