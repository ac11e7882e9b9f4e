"""ONNX Runtime decides as eager torch does on stored test tasks rendered by SAPIEN."""

from __future__ import annotations

import pytest

from garmentfw.bench.runtime import agreement, observations


@pytest.fixture(scope="module")
def stored():
    return observations("sapien_cloth", 3)


@pytest.mark.parametrize("policy", ["apsnet", "cloth_funnels"])
def test_onnx_runtime_gives_the_same_actions_on_stored_tasks(policy, stored):
    row = agreement(policy, stored, rounds=1)
    assert row["tasks"] == 3 and row["same_actions"] == 3
    assert row["max_abs_diff"] <= row["tolerance"]
    assert row["adopted"]
    assert row["network_ms_torch"] > 0 and row["network_ms_onnxruntime"] > 0
