"""Outside clients: LeRobot's own trainer (``lerobot-train``, ACT) trains on our export."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from garmentfw.cli.main import main
from garmentfw.keys import DECISION, OBS_IMAGE_TOP, OBS_MASK, OBS_STATE

REPO = "garmentfw/act_smoke"


def test_lerobot_train_runs_two_act_steps_on_an_export(tmp_path, capsys):
    pytest.importorskip("accelerate")
    trainer = Path(sys.executable).with_name("lerobot-train")
    assert trainer.exists() or shutil.which("lerobot-train"), "lerobot-train is not installed"
    run = tmp_path / "run"
    assert main(["run", "sim=fake", "task=fake", "policy=random", "reward=coverage",
                 "recorder=mcap", "snapshots=false", "episodes=3", "max_steps=2",
                 f"hydra.run.dir={run}"]) == 0
    assert main(["export", "lerobot", str(run), str(tmp_path / "out"), "--repo-id", REPO]) == 0
    root = tmp_path / "out" / REPO
    features = json.loads((root / "meta" / "info.json").read_text())["features"]
    assert features[OBS_MASK]["dtype"] == "image" and DECISION in features
    assert not [k for k, v in features.items() if k.startswith("observation.") and v["dtype"] == "bool"]
    # ACT's backbone takes 3-channel images: the 1-channel depth image is left out of its inputs
    inputs = {OBS_IMAGE_TOP: {"type": "VISUAL", "shape": [3, 128, 128]},
              OBS_MASK: {"type": "VISUAL", "shape": [3, 128, 128]},
              OBS_STATE: {"type": "STATE", "shape": list(features[OBS_STATE]["shape"])}}
    command = [str(trainer if trainer.exists() else shutil.which("lerobot-train")),
               f"--dataset.repo_id={REPO}", f"--dataset.root={root}", "--policy.type=act",
               "--policy.device=cpu", "--policy.push_to_hub=false",
               "--policy.pretrained_backbone_weights=null",
               f"--policy.input_features={json.dumps(inputs)}", "--steps=2", "--batch_size=2",
               "--num_workers=0", "--wandb.enable=false", "--save_checkpoint=false",
               f"--output_dir={tmp_path / 'act'}"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=tmp_path,
                          env={**os.environ, "HF_HUB_OFFLINE": "1", "HF_LEROBOT_HOME": str(tmp_path)})
    assert done.returncode == 0, done.stderr[-3000:]
    assert "End of training" in done.stdout + done.stderr
