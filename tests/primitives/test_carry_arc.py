"""The arc carry of the carrying primitives: a half ellipse from the pick to the release."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.primitives.config import FoldStepConfig
from garmentfw.primitives.pick_place import carry_paths, carry_speeds


def test_the_arc_rises_with_the_carry_and_ends_with_a_slow_approach():
    picks = np.array([[-0.3, 0.0, 0.01], [-0.3, 0.2, 0.01]])
    places = np.array([[0.3, 0.0, 0.01], [0.3, 0.2, 0.01]])
    config = FoldStepConfig(arc_height_ratio=0.3, arc_segments=8, place_offset_m=0.01, approach_m=0.02)
    paths = carry_paths(picks, places, config)
    speeds = carry_speeds(config)
    assert speeds == [config.move_speed_m_s] * 8 + [config.approach_speed_m_s]
    for path, pick, place in zip(paths, picks, places, strict=True):
        assert len(path) == len(speeds) + 1  # one leg per speed
        np.testing.assert_allclose(path[0], pick)
        np.testing.assert_allclose(path[-1], place + [0, 0, 0.01])  # released low
        np.testing.assert_allclose(path[-2], place + [0, 0, 0.03])  # after the approach
        chord = 0.5 * (path[0, 2] + path[-2, 2])  # the arc stands on the pick-to-approach line
        assert path[:, 2].max() - chord == pytest.approx(0.3 * 0.6)  # 0.3 of the 0.6 m carry
        assert np.all(np.diff(path[:-1, 0]) > 0)  # always towards the place


def test_a_short_arc_still_clears_the_lift_height_and_0_keeps_the_straight_carry():
    pick, place = np.array([[0.0, 0.0, 0.01]]), np.array([[0.05, 0.0, 0.01]])
    (arc,) = carry_paths(pick, place, FoldStepConfig(arc_height_ratio=0.3))
    chord = 0.5 * (arc[0, 2] + arc[-1, 2])
    assert arc[:, 2].max() - chord == pytest.approx(FoldStepConfig().lift_height_m)
    (straight,) = carry_paths(pick, place, FoldStepConfig())
    assert len(straight) == 4 and len(carry_speeds(FoldStepConfig())) == 3
