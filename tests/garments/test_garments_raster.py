"""Triangle rasterisation: the batched pass draws exactly what one triangle at a time draws."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.camera import top_down_camera, world_to_pixel
from garmentfw.garments import build_mesh, raster
from garmentfw.tasks import make_task


def _one_at_a_time(pixels, triangles, shape, monkeypatch):
    monkeypatch.setattr(raster, "_BOX_PX", 0)  # every triangle through the per-triangle loop
    return raster.rasterize_triangles(pixels, triangles, shape)


@pytest.mark.parametrize("category", ["long_sleeve", "pants", "skirt"])
def test_a_garment_is_drawn_as_one_triangle_at_a_time_draws_it(category, monkeypatch):
    camera = top_down_camera()
    mesh = build_mesh(make_task(category, "train", 1).garment)
    pixels = world_to_pixel(camera, mesh.rest_positions * 1.7)
    batched = raster.rasterize_triangles(pixels, mesh.triangles, (camera.height, camera.width))
    assert batched.sum() > 1000
    assert np.array_equal(batched, _one_at_a_time(pixels, mesh.triangles,
                                                  (camera.height, camera.width), monkeypatch))


def test_large_clipped_and_degenerate_triangles_take_the_same_path(monkeypatch):
    rng = np.random.default_rng(4)
    big = rng.uniform(-20.0, 30.0, size=(60, 2))  # large ones, some past the image's edge
    small = rng.uniform(35.0, 60.0, size=(60, 1, 2)) + rng.normal(0.0, 1.5, size=(60, 3, 2))
    pixels = np.vstack([big, small.reshape(-1, 2)])
    pixels[5] = pixels[6]  # a degenerate triangle below
    triangles = np.vstack([rng.integers(0, 60, size=(20, 3)), 60 + np.arange(180).reshape(-1, 3),
                           [[5, 6, 7]]])
    batched = raster.rasterize_triangles(pixels, triangles, (64, 64))
    assert 0 < batched.sum() < 64 * 64
    assert np.array_equal(batched, _one_at_a_time(pixels, triangles, (64, 64), monkeypatch))


def test_a_unit_square_of_two_triangles_covers_its_pixel_centres():
    pixels = np.array([[1.0, 1.0], [1.0, 4.0], [4.0, 4.0], [4.0, 1.0]])
    mask = raster.rasterize_triangles(pixels, np.array([[0, 1, 2], [0, 2, 3]]), (6, 6))
    expected = np.zeros((6, 6), bool)
    expected[1:5, 1:5] = True  # centres on the edges count as inside
    assert np.array_equal(mask, expected)
