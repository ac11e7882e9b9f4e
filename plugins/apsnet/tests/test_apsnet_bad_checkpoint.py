"""A missing, corrupt or mismatched checkpoint fails when the recipe is composed: one line, no run."""

from __future__ import annotations

import shutil

import pytest
from garmentfw_apsnet.configuration import APSNetConfig

from garmentfw.cli.main import main

SHIPPED = APSNetConfig.SHIPPED
FAKE = ["sim=fake", "task=fake", "reward=none", "recorder=none", "episodes=1", "max_steps=1",
        "snapshots=false"]


def _corrupt(tmp_path):
    folder = tmp_path / "corrupt"
    shutil.copytree(SHIPPED / "cpu", folder)
    (folder / "checkpoint.json").write_text('{"format": ')
    return folder


def _without_manifest(tmp_path):
    folder = tmp_path / "bare"
    shutil.copytree(SHIPPED / "cpu", folder)
    (folder / "checkpoint.json").unlink()
    return folder


CASES = [
    (lambda tmp: ["policy=apsnet", "policy.checkpoint=nope"],
     "policy.checkpoint = 'nope' is neither a folder nor a shipped checkpoint (shipped: cpu, goal_cpu, pp_cpu, sfling_cpu)"),
    (lambda tmp: ["policy=apsnet", f"policy.checkpoint={_corrupt(tmp)}"], "checkpoint.json cannot be read"),
    (lambda tmp: ["policy=apsnet", f"policy.checkpoint={_without_manifest(tmp)}"], "checkpoint.json is missing"),
    (lambda tmp: ["policy=apsnet", "policy.checkpoint=cpu", "policy.preset=paper"],
     "was trained with policy.preset=cpu, this run has policy.preset=paper"),
    (lambda tmp: ["policy=apsnet_no_kpr", "policy.checkpoint=cpu"],
     "was trained with policy.keypoint_reward=True, this run has policy.keypoint_reward=False"),
    (lambda tmp: ["policy=flingbot", f"policy.checkpoint={SHIPPED / 'cpu'}"], "holds a 'apsnet' network"),
    (lambda tmp: ["policy=apsnet", "policy.transforms=nosuch"], "policy.transforms = 'nosuch': unknown transform set 'nosuch'"),
]


@pytest.mark.parametrize(("overrides", "expected"), CASES)
def test_a_bad_checkpoint_is_one_line_before_a_run_directory_exists(tmp_path, capsys, overrides,
                                                                    expected):
    code = main(["run", *FAKE, *overrides(tmp_path), f"hydra.run.dir={tmp_path / 'run'}"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and expected in err[0], err
    assert not (tmp_path / "run").exists()
