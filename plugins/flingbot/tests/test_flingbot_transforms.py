import numpy as np
import pytest

from garmentfw.errors import ConfigError
from garmentfw.spatial import known_sets, transform_set


def test_the_plugins_register_their_transform_sets():
    sets = known_sets()
    assert {"standard", "flingbot"} <= set(sets) and all(s.name == n for n, s in sets.items())
    flingbot = transform_set("flingbot")
    assert len(flingbot) == 17 * 5 and flingbot.fling_allowed.all()  # rotations over [-90, 90]
    np.testing.assert_allclose(np.degrees(flingbot.rotations_rad), np.linspace(-90, 90, 17))
    assert flingbot.scales == (1.0, 1.5, 2.0, 2.5, 2.75)
    with pytest.raises(ConfigError, match=r"unknown transform set 'nine'.*install the plugin"):
        transform_set("nine")
