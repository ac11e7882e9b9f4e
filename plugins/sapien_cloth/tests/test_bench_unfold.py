"""``garmentfw bench unfold``: its measurement on a small subset and its argument errors."""

from __future__ import annotations

import pytest
from garmentfw_sapien_cloth.bench.unfold import FLINGS, main, measure


def test_bench_unfold_measures_the_shoulder_fling_on_the_first_tasks():
    result = measure("long_sleeve", hard=2, easy=1, folds=False, progress=False)
    assert result["tasks"] == 2 and result["easy_tasks"] == 1 and result["diverged"] == 0
    curves = result["curves"]
    assert len(curves) == 2 and all(len(c) == FLINGS + 1 for c in curves)
    # the stored tasks 0 and 1: 0.34 -> 0.68 and 0.29 -> 0.68 after one fling
    assert all(c[1] > c[0] + 0.2 for c in curves)
    assert result["cov_1fling"] == pytest.approx(sum(c[1] for c in curves) / 2, abs=1e-3)
    assert result["cov_3flings"] >= result["cov_1fling"] - 0.05
    assert 0.0 < result["flat_before"] <= 1.05 and 0.0 < result["flat_after"] <= 1.05
    assert result["fold_within_2cm"] is None


@pytest.mark.parametrize("args", [["--fling", "bogus=1"], ["--fling", "swing_speed_m_s=fast"],
                                  ["--fling", "on_unreachable=1"]])
def test_bench_unfold_rejects_a_bad_fling_override(args, capsys):
    with pytest.raises(SystemExit, match="numeric FlingConfig field"):
        main(args)
