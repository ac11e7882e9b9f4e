import math

import numpy as np
import pytest

from garmentfw.camera import pixel_to_world, pixel_to_world_at_depth, top_down_camera, world_to_pixel
from garmentfw.types import PrimitiveAction, PrimitiveKind


def test_action_validates_shapes():
    with pytest.raises(ValueError, match=r"\(K, 3\)"):
        PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="must match"):
        PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.zeros((1, 3)),
                        places_world=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="arms"):
        PrimitiveAction(kind=PrimitiveKind.FLING, picks_world=np.zeros((2, 3)), arms=("left",))


def test_top_down_camera_centre_and_scale():
    camera = top_down_camera(width=128, height=128, height_m=2.0, fovy_rad=math.radians(39.6))
    centre = pixel_to_world(camera, np.array([[63.5, 63.5]]))[0]
    np.testing.assert_allclose(centre, [0.0, 0.0, 0.0], atol=1e-12)
    # The image spans 2 * 2 m * tan(19.8 deg) = 1.440 m on the table.
    top_left = pixel_to_world(camera, np.array([[-0.5, -0.5]]))[0]
    assert top_left[0] == pytest.approx(-0.7201, abs=1e-3)
    assert top_left[1] == pytest.approx(+0.7201, abs=1e-3)  # rows grow towards -y


def test_pixel_world_round_trip_with_depth_and_plane():
    camera = top_down_camera()
    rng = np.random.default_rng(0)
    pixels = rng.uniform(0, 127, (50, 2))
    on_table = pixel_to_world(camera, pixels)
    np.testing.assert_allclose(on_table[:, 2], 0.0, atol=1e-12)
    np.testing.assert_allclose(world_to_pixel(camera, on_table), pixels, atol=1e-9)
    lifted = pixel_to_world(camera, pixels, depth_m=np.full(50, 1.5))
    np.testing.assert_allclose(lifted[:, 2], 0.5, atol=1e-12)
    np.testing.assert_allclose(world_to_pixel(camera, lifted), pixels, atol=1e-9)


def test_a_pixel_back_projects_at_the_depth_under_it_clipped_to_the_image():
    camera = top_down_camera()
    depth = np.full((128, 128), 2.0)
    depth[10, 20] = 1.9  # a point 0.1 m above the table
    point = pixel_to_world_at_depth(camera, np.array([10.2, 19.8]), depth)
    assert point[2] == pytest.approx(0.1, abs=1e-12)
    np.testing.assert_allclose(world_to_pixel(camera, point), [10.2, 19.8], atol=1e-9)
    outside = pixel_to_world_at_depth(camera, np.array([-3.0, 140.0]), depth)  # edge depth
    assert outside[2] == pytest.approx(0.0, abs=1e-12)
