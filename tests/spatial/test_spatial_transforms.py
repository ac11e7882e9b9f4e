import math
import subprocess
import sys

import numpy as np
import pytest

from garmentfw.camera import top_down_camera, world_to_pixel
from garmentfw.spatial import (
    TransformSet,
    decode_action,
    transform_images,
    transform_images_torch,
    transform_observation,
    transform_set,
)
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import PrimitiveKind


def test_the_standard_set():
    aps = transform_set("standard")
    assert len(aps) == 80
    np.testing.assert_allclose(np.degrees(aps.rotations_rad), np.arange(16) * 22.5 - 180.0)
    assert aps.scales == (0.75, 1.0, 1.5, 2.0, 2.5)
    assert aps.fling_allowed.sum() == 9 * 5  # -90 .. 90 deg
    assert aps.index(3, 2) == 17 and aps.transforms[17].scale == 1.5


def test_round_trip_is_exact_for_every_transform():
    aps = transform_set()
    rng = np.random.default_rng(0)
    pixels = rng.uniform(0, 127, size=(500, 2))
    for k in range(len(aps)):
        back = aps.to_original(k, aps.to_transformed(k, pixels))
        np.testing.assert_allclose(back, pixels, atol=1e-9)
    camera = top_down_camera()
    k = np.arange(len(aps)).repeat(5)
    pixels = rng.uniform(0, 127, size=(len(k), 2))
    world = aps.to_world(camera, k, pixels)
    assert np.abs(world[:, 2]).max() < 1e-12  # on the table plane
    np.testing.assert_allclose(world_to_pixel(camera, world), aps.to_original(k, pixels), atol=1e-9)


@pytest.mark.parametrize("backend", ["numpy", "torch"])
def test_every_inverse_is_exact_to_half_a_pixel(backend):
    """Warp images of the original row/col coordinates: each transformed pixel must show the
    original pixel that ``to_original`` names."""
    aps = transform_set()
    rows, cols = np.meshgrid(np.arange(128.0), np.arange(128.0), indexing="ij")
    coords = np.stack([rows, cols], -1).astype(np.float32)
    if backend == "numpy":
        warped = transform_images(aps, coords, fill=-1.0)
    else:
        pytest.importorskip("torch")
        warped = transform_images_torch(aps, coords.transpose(2, 0, 1), fill=-1.0)
        warped = warped.permute(0, 2, 3, 1).numpy()
    grid = aps.sampling_grid()
    inside = (grid >= 0).all(-1) & (grid <= 127).all(-1)
    for k in range(len(aps)):
        error = np.abs(warped[k][inside[k]] - grid[k][inside[k]]).max()
        assert error <= 0.5, f"transform {k}: {error} px"
    assert inside.sum() > 0.5 * inside.size


def test_dot_lands_where_the_inverse_says():
    aps = transform_set()
    image = np.zeros((128, 128), np.float32)
    image[80, 40] = 1.0  # original pixel (80, 40)
    warped = transform_images(aps, image, interpolation="nearest")
    for k in range(len(aps)):
        hits = np.argwhere(warped[k] > 0)
        where = aps.to_transformed(k, np.array([80.0, 40.0]))
        if aps.transforms[k].scale >= 1.5 and (where >= 0).all() and (where <= 127).all():
            assert len(hits) >= 1  # samples closer than 1 / sqrt(2) px miss no pixel
        for hit in hits:  # zoomed-in transforms repeat the dot over several pixels
            assert np.abs(aps.to_original(k, hit) - [80, 40]).max() <= 0.5


def test_numpy_and_torch_backends_agree():
    pytest.importorskip("torch")
    obs = garment_observation(rotation_rad=0.3)
    aps = transform_set()
    a = transform_observation(aps, obs)
    b = transform_observation(aps, obs, backend="torch")
    np.testing.assert_array_equal(a.mask, b.mask.numpy())
    assert np.abs(a.depth - b.depth.numpy()).max() < 1e-3
    assert np.abs(a.rgb.astype(float) - b.rgb.permute(0, 2, 3, 1).numpy() * 255).max() < 4.0


def test_decoded_fling_and_pick_place_geometry():
    ts = TransformSet(
        rotations_rad=(0.0, math.pi / 2),
        scales=(1.0, 2.0),
        fling_half_width_px=10.0,
        place_distance_px=8.0,
    )
    obs = garment_observation()
    c = 63.5
    fling = decode_action(ts, obs, PrimitiveKind.FLING, ts.index(0, 0), 60, 63)
    np.testing.assert_allclose(fling.picks_pixel, [[60, 53], [60, 73]])
    assert fling.arms == ("left", "right") and fling.picks_world[0, 0] < fling.picks_world[1, 0]
    np.testing.assert_allclose(
        world_to_pixel(obs.camera, fling.picks_world), fling.picks_pixel, atol=1e-9
    )
    # rotation 90 deg: the grasp axis runs along world +y, i.e. up the image (decreasing rows)
    up = decode_action(ts, obs, PrimitiveKind.FLING, ts.index(1, 0), c, c)
    np.testing.assert_allclose(up.picks_pixel, [[c + 10, c], [c - 10, c]], atol=1e-9)
    assert up.picks_world[0, 1] < up.picks_world[1, 1]
    # scale 2: the same transformed width spans half as many original pixels
    zoom = decode_action(ts, obs, PrimitiveKind.FLING, ts.index(0, 1), c, c)
    assert np.linalg.norm(zoom.picks_pixel[1] - zoom.picks_pixel[0]) == pytest.approx(10.0)
    pp = decode_action(ts, obs, PrimitiveKind.PICK_PLACE, ts.index(1, 1), c, c)
    np.testing.assert_allclose(pp.picks_pixel, [[c, c]], atol=1e-9)
    np.testing.assert_allclose(pp.places_pixel, [[c - 4, c]], atol=1e-9)
    assert pp.places_world[0, 1] > pp.picks_world[0, 1]  # placed towards +y
    assert pp.choice.rotation_rad == pytest.approx(math.pi / 2) and pp.choice.scale == 2.0
    assert pp.choice.transform_index == 3 and len(pp.arms) == 1
    assert (pp.choice.value, pp.choice.value_map) == (None, None)  # decoded, not scored


def test_importing_the_core_areas_does_not_import_torch():
    code = (
        "import sys, garmentfw.spatial, garmentfw.metrics, garmentfw.rewards, garmentfw.policies;"
        "import garmentfw.builtin.metrics, garmentfw.builtin.policies;"
        "assert 'torch' not in sys.modules, 'torch imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
