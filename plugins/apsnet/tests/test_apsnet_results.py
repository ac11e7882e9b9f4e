import json

import pytest
from garmentfw_apsnet.results import r_cik, row


def test_r_cik_of_a_final_state_and_the_table_row(tmp_path):
    assert r_cik({"coverage": 1.0, "iou": 1.0, "kd_norm": 0.0}) == pytest.approx(0.6)
    assert r_cik({"coverage": 0.5, "iou": 0.25, "kd_norm": 3.0}) == pytest.approx(0.1 + 0.1 - 0.4)
    finals = [{"coverage": c, "iou": 0.5, "kd_norm": 0.5, "kd": 0.2} for c in (0.4, 0.6)]
    stat = {"mean": 0.5, "low": 0.4, "high": 0.6}
    (tmp_path / "metrics.json").write_text(json.dumps({
        "episodes": [{"final": f} for f in finals],
        "final": {"coverage": stat, "iou": stat, "kd": stat}}))
    text = row("demo", tmp_path)
    assert text.startswith("| demo | 2 | 0.500 [0.400, 0.600]")
    assert "0.100 [0.080, 0.120]" in text  # R_CIK: 0.2 c + 0.2 - 0.2
