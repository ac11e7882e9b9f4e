"""`garmentfw bench fold`: flat garments folded by two motions, scored against the ideal fold."""

from __future__ import annotations

import json

import pytest

from garmentfw.cli.main import main


def test_one_long_sleeve_folds_with_both_motions(capsys):
    assert main(["bench", "fold", "--tasks", "1", "--category", "long_sleeve", "--json",
                 "--set", "arc_height_ratio=0.3"]) == 0
    result = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert result["rig"] == "pickers" and result["configured"]["arc_height_ratio"] == 0.3
    rows = result["categories"]["long_sleeve"]
    assert set(rows) == {"configured", "straight"}
    for row in rows.values():  # measured: IoU 0.87-0.89 on test task 0
        assert row["reachable"] == 1.0 and 0.8 < row["iou"] <= 1.0 and row["distance_m"] < 0.06


def test_an_unknown_field_is_one_line():
    from garmentfw_sapien_cloth.bench.fold import main as bench

    from garmentfw.errors import ConfigError

    with pytest.raises(ConfigError, match="--set 'arc=1': give FIELD=VALUE with a fold_step field"):
        bench(["--set", "arc=1"])
