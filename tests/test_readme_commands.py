"""The README's commands run as written.

Every command in the README's ``bash`` blocks is classified here, so that a new one needs a
decision: the quick ones (seconds) are run verbatim, in order, in one temporary folder; the runs
on the default SAPIEN simulator are composed as written (every override must be a field of the
selected components) and then run on the fake simulator; the remaining slow ones (minutes) have
their options checked against their ``--help``. About 30 s in all.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from garmentfw.config.recipes import compose_recipe, sweep_variants

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
VENV_BIN = ".venv/bin/"

QUICK = [  # run in this order, exactly as written (later ones read what earlier ones wrote)
    ".venv/bin/garmentfw plugins",
    ".venv/bin/garmentfw plugins --json",
    ".venv/bin/garmentfw recipes",
    ".venv/bin/garmentfw run sim=fake sim.spacing_m=0.02 seed=3",
    ".venv/bin/garmentfw run sim=fake hydra.run.dir=runs/quick",
    ".venv/bin/garmentfw inspect runs/quick/episodes/episode_0000.mcap",
    ".venv/bin/garmentfw inspect runs/quick",
    ".venv/bin/garmentfw export lerobot runs/quick out/ --repo-id me/unfold",
    ".venv/bin/garmentfw garments show --out garments.png",
    ".venv/bin/garmentfw spatial show --out spatial.png",
    ".venv/bin/garmentfw bench --list",
    ".venv/bin/python -c \"import gymnasium, garmentfw.gym; print(gymnasium.make('garmentfw/Unfold-v0', sim='fake', task='fake').reset(seed=0)[0]['rgb'].shape)\"",
]
SAPIEN_RUNS = [  # tens of seconds each on the SAPIEN simulator: composed, then run with sim=fake
    ".venv/bin/garmentfw run policy=stretch_corner",
    ".venv/bin/garmentfw run -m seed=0,1,2 hydra/launcher=joblib",
    ".venv/bin/garmentfw run --recipe eval num_workers=2",
]
SLOW = [  # minutes: options checked against --help (make: the target exists)
    ".venv/bin/garmentfw bench unfold --json",
    ".venv/bin/garmentfw bench policy --no-paper",
    ".venv/bin/garmentfw train",
    ".venv/bin/garmentfw eval policy=apsnet policy.checkpoint=cpu num_workers=2 hydra.run.dir=runs/eval/apsnet",
    ".venv/bin/garmentfw train train=flingbot_cpu",
    ".venv/bin/garmentfw results --paper apsnet=runs/eval/apsnet",
    ".venv/bin/garmentfw keypoints dataset runs/train/apsnet_cpu out/keypoints",
    '.venv/bin/garmentfw run --recipe unfold_fold "policy.keypoints={name: deeplab, checkpoint: cpu}" num_workers=2 hydra.run.dir=runs/fold/pipeline',
    ".venv/bin/garmentfw fold-eval pipeline=runs/fold/pipeline",
    ".venv/bin/garmentfw run -m --recipe repro_sweep hydra/launcher=joblib hydra.sweep.dir=runs/repro",
    ".venv/bin/garmentfw report runs/repro --out runs/report",
    ".venv/bin/garmentfw act --rgb rgb.png --depth depth.png --mask mask.png --camera camera.json policy=apsnet policy.checkpoint=cpu",
    ".venv/bin/garmentfw bench workers --policy apsnet",
    ".venv/bin/garmentfw bench workers --profile --workers 2",
    ".venv/bin/garmentfw bench runtime",
    "make demo",
    "make test",
]


def readme_commands() -> list[str]:
    """Every command line of the README's ``bash`` blocks, without its trailing comment."""
    blocks = re.findall(r"^```bash\n(.*?)^```", README.read_text(), flags=re.S | re.M)
    lines = (re.sub(r"\s+#.*$", "", line).strip() for block in blocks for line in block.splitlines())
    return [line for line in lines if line]


def _shell(command: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """Run ``command`` as written, with ``.venv/bin/`` meaning this interpreter's folder."""
    bin_dir = Path(sys.executable).parent
    line = command.replace(VENV_BIN, f"{bin_dir}/", 1) if command.startswith(VENV_BIN) else command
    env = {**os.environ, "HF_HUB_OFFLINE": "1"}
    return subprocess.run(line, shell=True, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="module")
def cli():
    if not (Path(sys.executable).parent / "garmentfw").exists():
        pytest.skip("the garmentfw script is not installed beside this interpreter")


def test_every_readme_command_is_classified():
    found = readme_commands()
    assert len(found) == len(set(found))
    assert sorted(found) == sorted(QUICK + SAPIEN_RUNS + SLOW)


def test_quick_readme_commands_run_as_written(cli, tmp_path):
    for command in QUICK:
        done = _shell(command, tmp_path)
        assert done.returncode == 0, f"{command}\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
    assert (tmp_path / "runs" / "quick" / "metrics.json").is_file()
    assert (tmp_path / "out" / "me" / "unfold" / "meta" / "info.json").is_file()
    assert (tmp_path / "garments.png").stat().st_size > 10_000
    assert (tmp_path / "spatial.png").stat().st_size > 10_000


def _overrides(command: str) -> tuple[bool, str, list[str]]:
    words = shlex.split(command)[2:]  # after `garmentfw run`
    recipe = "config"
    if "--recipe" in words:
        at = words.index("--recipe")
        recipe = words[at + 1]
        del words[at:at + 2]
    return "-m" in words, recipe, [w for w in words if w != "-m"]


@pytest.mark.parametrize("command", SAPIEN_RUNS)
def test_sapien_runs_compose_as_written_and_run_on_the_fake_simulator(cli, tmp_path, command):
    multirun, recipe, overrides = _overrides(command)
    for variant in sweep_variants(overrides) if multirun else [overrides]:
        cfg = compose_recipe(recipe, variant, return_hydra_config=True)
        assert cfg.sim.name == "sapien_cloth"
    fast = " sim=fake episodes=3 max_steps=2" if recipe == "eval" else " sim=fake"
    done = _shell(command + fast, tmp_path)
    assert done.returncode == 0, f"{command}\n{done.stderr[-2000:]}"
    assert done.stdout.count("run directory:") == (3 if multirun else 1)


def test_slow_readme_commands_have_valid_options(cli, tmp_path):
    for command in SLOW:
        words = shlex.split(command)
        if words[0] == "make":
            done = subprocess.run(["make", "-n", words[1]], cwd=ROOT, capture_output=True,
                                  text=True, timeout=60)
            assert done.returncode == 0, done.stderr
            continue
        done = _shell(f"{command.split(' --')[0]} --help", tmp_path)
        assert done.returncode == 0, done.stderr
        for option in (w for w in words if w.startswith("--")):
            assert option in done.stdout, (command, option)
