"""encode_action: the inverse of decode_action on a transform set, and the nearest action otherwise."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.spatial import decode_action, encode_action, transform_set
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import PrimitiveAction, PrimitiveKind


@pytest.mark.parametrize("kind", [PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE])
def test_a_decoded_action_encodes_back_exactly(kind):
    transforms, observation = transform_set("standard"), garment_observation()
    rng = np.random.default_rng(3)
    allowed = np.flatnonzero(transforms.fling_allowed if kind is PrimitiveKind.FLING
                             else np.ones(len(transforms), bool))
    for _ in range(30):
        k, (row, col) = int(rng.choice(allowed)), rng.integers(24, 104, 2)
        action = decode_action(transforms, observation, kind, k, int(row), int(col))
        code = encode_action(transforms, action)
        assert code.error_px < 1e-6
        again = decode_action(transforms, observation, kind, code.transform_index, *code.pixel)
        assert np.allclose(np.sort(again.picks_pixel, 0), np.sort(action.picks_pixel, 0))


def test_an_arbitrary_action_encodes_to_its_nearest_and_says_how_far():
    transforms, observation = transform_set("standard"), garment_observation()
    grasps = np.array([[64.0, 40.3], [70.0, 81.7]])  # not on the transform grid
    action = PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=np.zeros((2, 3)),
                             picks_pixel=grasps)
    code = encode_action(transforms, action)
    decoded = decode_action(transforms, observation, PrimitiveKind.FLING,
                            code.transform_index, *code.pixel).picks_pixel
    errors = [np.linalg.norm(decoded - grasps, axis=1).max(),
              np.linalg.norm(decoded[::-1] - grasps, axis=1).max()]
    assert min(errors) == pytest.approx(code.error_px)
    assert 0 < code.error_px < 4.0
    assert transforms.fling_allowed[code.transform_index]


def test_an_action_without_pixels_needs_a_camera():
    action = PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="camera"):
        encode_action(transform_set("standard"), action)
    observation = garment_observation()
    world = np.array([[-0.1, 0.0, 0.0], [0.1, 0.05, 0.0]])
    action = PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=world)
    assert encode_action(transform_set("standard"), action, observation.camera).error_px < 4.0
