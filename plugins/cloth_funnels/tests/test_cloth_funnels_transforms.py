import numpy as np

from garmentfw.spatial import transform_set


def test_cloth_funnels_transform_set():
    funnels = transform_set("cloth_funnels")
    assert len(funnels) == 17 * 5 and funnels.fling_allowed.sum() == 9 * 5  # flings in [-90, 90]
    np.testing.assert_allclose(np.degrees(funnels.rotations_rad), np.linspace(-180, 180, 17))
    assert funnels.scales == (1.0, 1.5, 2.0, 2.5, 3.0)
