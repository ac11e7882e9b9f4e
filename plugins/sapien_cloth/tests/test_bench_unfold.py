"""``garmentfw bench unfold``: its measurement on a small subset and its argument errors."""

from __future__ import annotations

import numpy as np
import pytest
from garmentfw_sapien_cloth.bench.unfold import FLINGS, main, measure


def test_bench_unfold_measures_the_shoulder_fling_on_the_first_tasks():
    result = measure("long_sleeve", hard=4, easy=1, folds=False, progress=False)
    assert result["tasks"] == 4 and result["easy_tasks"] == 1 and result["diverged"] == 0
    curves = np.array(result["curves"])
    assert curves.shape == (4, FLINGS + 1)
    # the stored tasks 0-3: 0.69 / 0.49 / 0.48 / 0.39 -> 0.90 / 0.49 / 0.85 / 0.90 after one
    # fling (task 1's shoulders are out of reach)
    assert curves[:, 1].mean() > curves[:, 0].mean() + 0.2, curves
    assert np.sum(curves[:, 1] > curves[:, 0] + 0.15) >= 3, curves
    assert result["cov_1fling"] == pytest.approx(curves[:, 1].mean(), abs=1e-3)
    assert result["cov_3flings"] >= result["cov_1fling"] - 0.05
    assert 0.0 < result["flat_before"] <= 1.05 and 0.0 < result["flat_after"] <= 1.05
    assert result["fold_within_2cm"] is None


@pytest.mark.parametrize("args", [["--fling", "bogus=1"], ["--fling", "swing_speed_m_s=fast"],
                                  ["--fling", "on_unreachable=1"]])
def test_bench_unfold_rejects_a_bad_fling_override(args, capsys):
    with pytest.raises(SystemExit, match="numeric FlingConfig field"):
        main(args)
