"""The real-world warp: a tilted camera's RGB-D image -> the policy's top-down view.

A synthetic table scene (:mod:`garmentfw.realworld.synthetic`, exact ray casting) is seen by a
camera 35 degrees from vertical in front of the table, like a real cell's, and by the top-down
camera; the warped tilted images must match the top-down rendering to about a pixel.
"""

from __future__ import annotations

import dataclasses
import json
import math

import cv2
import numpy as np
import pytest

from garmentfw.camera import pixel_to_world, top_down_camera, world_to_pixel
from garmentfw.errors import ConfigError
from garmentfw.realworld import (
    Box,
    Disc,
    RealCamera,
    RealImages,
    TableScene,
    camera_file_dict,
    check_table_plane,
    depth_to_m,
    look_at_camera,
    parse_camera,
    render_scene,
    warp_to_top_down,
)

TILT_RAD = math.radians(35.0)
DISTANCE_M = 2.0
DISCS = (Disc((0.0, 0.0), 0.12), Disc((0.3, 0.2), 0.08), Disc((-0.35, -0.25), 0.1),
         Disc((0.25, -0.3), 0.07))
TOP = top_down_camera()


def tilted(distance_m: float = DISTANCE_M, tilt_rad: float = TILT_RAD, **kwargs):
    """A camera in front of the table (-y), ``tilt_rad`` from vertical, aimed at its centre."""
    eye = (0.0, -distance_m * math.sin(tilt_rad), distance_m * math.cos(tilt_rad))
    return look_at_camera(eye, (0.0, 0.0, 0.0), **kwargs)


def centroid(mask: np.ndarray) -> np.ndarray:
    rows, cols = np.nonzero(mask)
    return np.array([rows.mean(), cols.mean()])


def millimetres(depth_m: np.ndarray) -> np.ndarray:
    """The depth as a 16-bit PNG in millimetres stores it, back in metres."""
    return (np.rint(depth_m * 1000.0).astype(np.uint16) * 0.001).astype(np.float32)


def test_a_table_pattern_seen_from_a_tilt_warps_onto_the_top_down_rendering():
    scene = TableScene(discs=DISCS)
    camera = tilted()
    rgb, depth, mask = render_scene(camera, scene)
    top_rgb, top_depth, top_mask = render_scene(TOP, scene)
    view = warp_to_top_down(rgb, millimetres(depth), mask, camera, TOP)
    assert view.seen.all() and not view.filled.any()  # 640 x 480 sees the whole view, densely
    np.testing.assert_allclose(view.depth, top_depth, atol=0.001)  # mm quantisation, m
    labels, count = _labelled(top_mask)
    assert count == len(DISCS)
    for index in range(1, count + 1):  # each patch where the top-down camera sees it
        truth = labels == index
        warped = view.mask & _near(truth)
        shift = np.abs(centroid(warped) - centroid(truth))
        assert shift.max() < 0.15, (index, shift)  # measured: at most 0.08 px
        assert abs(int(warped.sum()) - int(truth.sum())) <= 0.03 * truth.sum()
    # a few boundary pixels differ (measured: 8 of the outline's 250)
    outline = int((top_mask ^ cv2.erode(top_mask.astype(np.uint8), np.ones((3, 3))).astype(bool)).sum())
    assert int((view.mask ^ top_mask).sum()) <= 0.1 * outline
    colour_error = np.abs(view.rgb.astype(int) - top_rgb.astype(int))  # 0-255 levels
    assert colour_error.mean() < 1.5 and np.percentile(colour_error, 99) < 8


def _labelled(mask: np.ndarray) -> tuple[np.ndarray, int]:
    count, labels = cv2.connectedComponents(mask.astype(np.uint8))
    return labels, count - 1


def _near(region: np.ndarray, radius_px: int = 3) -> np.ndarray:
    size = 2 * radius_px + 1
    return cv2.dilate(region.astype(np.uint8), np.ones((size, size))).astype(bool)


def test_a_raised_garment_lands_where_the_top_down_camera_sees_it_not_where_the_table_would():
    box = Box((-0.15, 0.05), (0.15, 0.25), 0.10)  # a 10 cm high heap, 30 x 20 cm
    scene = TableScene(boxes=(box,))
    camera = tilted()
    rgb, depth, mask = render_scene(camera, scene)
    _rgb, top_depth, top_mask = render_scene(TOP, scene)
    view = warp_to_top_down(rgb, millimetres(depth), mask, camera, TOP)
    seen = view.seen
    rows = np.nonzero(top_mask.any(axis=1))[0]
    near_edge, far_edge = rows.max(), rows.min()  # the camera stands at the larger rows (-y)
    assert np.nonzero(view.mask.any(axis=1))[0].max() == near_edge
    # its far edge borders the hidden strip: the table part of that pixel row is not seen
    assert far_edge - np.nonzero((view.mask & seen).any(axis=1))[0].min() in (0, 1)
    assert int(((view.mask ^ top_mask) & seen).sum()) <= 30
    inner = cv2.erode(top_mask.astype(np.uint8), np.ones((3, 3))).astype(bool)  # off its edges,
    np.testing.assert_allclose(view.depth[inner], top_depth[inner], atol=0.003)  # where the sides
    # seen from the tilt (no top-down area) share sub-cells with the top
    # a table-plane homography (no depth) puts the heap 0.10 m x tan(35 deg) = 7 cm (6 px) too far
    pixels = np.stack(np.nonzero(mask), 1).astype(float)
    flat = world_to_pixel(TOP, pixel_to_world(camera, pixels))
    assert far_edge - flat[:, 0].min() > 4.0  # its far edge, seen over the heap's top
    # behind the heap (the rows beyond its far edge) the table is hidden from the tilted camera:
    # from where the top-down camera sees past the heap's far edge to where the tilted camera's
    # ray over that edge meets the table, about 7 px; filled from both of its sides
    columns = top_mask.any(axis=0)
    hidden = ~seen & (np.arange(128)[:, None] < far_edge) & columns[None, :]
    eye, top_m = camera.world_from_camera[:3, 3], TOP.world_from_camera[2, 3]
    shadow_end_m = box.high_m[1] + box.height_m * (box.high_m[1] - eye[1]) / (eye[2] - box.height_m)
    visible_from_m = box.high_m[1] * top_m / (top_m - box.height_m)
    expected_px = (shadow_end_m - visible_from_m) * TOP.intrinsics[1, 1] / top_m
    assert abs(hidden.sum() / columns.sum() - expected_px) < 1.0, (hidden.sum() / columns.sum(), expected_px)
    assert view.filled[hidden].all()
    assert 0.2 < view.mask[hidden].mean() < 0.7  # the heap's side of the strip


def test_pixels_outside_the_real_view_are_bare_table():
    camera = tilted(distance_m=1.0, tilt_rad=math.radians(30.0))  # sees the middle of the table only
    scene = TableScene(discs=DISCS[:1])
    rgb, depth, mask = render_scene(camera, scene)
    view = warp_to_top_down(rgb, depth, mask, camera, TOP)
    assert view.unseen.mean() > 0.3 and view.seen.mean() > 0.2
    assert not view.mask[view.unseen].any()
    assert view.mask.sum() > 0.9 * render_scene(TOP, scene)[2].sum()


def test_the_camera_file_round_trips_and_its_projection_is_the_camera_models():
    camera = tilted()
    loaded = parse_camera(json.loads(json.dumps(camera_file_dict(camera, depth_unit_m=0.00025))))
    np.testing.assert_array_equal(loaded.model.intrinsics, camera.intrinsics)
    np.testing.assert_array_equal(loaded.model.world_from_camera, camera.world_from_camera)
    assert (loaded.model.width, loaded.model.height, loaded.depth_unit_m) == (640, 480, 0.00025)
    points = np.array([[0.1, -0.2, 0.0], [-0.3, 0.25, 0.08]])
    np.testing.assert_allclose(loaded.project(points), world_to_pixel(camera, points), atol=1e-9)


def test_with_lens_distortion_pixels_project_into_the_original_image():
    camera = RealCamera(model=tilted(), distortion=np.array([-0.12, 0.05, 0.001, -0.0005, 0.0]))
    points = np.array([[0.1, -0.2, 0.0], [-0.3, 0.25, 0.08], [0.5, 0.4, 0.0]])
    distorted = camera.project(points)
    k = camera.model.intrinsics
    undone = cv2.undistortPoints(distorted[:, ::-1].reshape(-1, 1, 2).astype(np.float64), k,
                                 camera.distortion, P=k).reshape(-1, 2)[:, ::-1]
    np.testing.assert_allclose(undone, world_to_pixel(camera.model, points), atol=0.01)
    assert np.abs(distorted - world_to_pixel(camera.model, points)).max() > 1.0


def test_depth_units():
    camera = RealCamera(model=tilted())
    np.testing.assert_allclose(depth_to_m(np.array([[0, 1500]], np.uint16), camera), [[0.0, 1.5]])
    np.testing.assert_allclose(depth_to_m(np.array([[np.nan, 1.25]], np.float32), camera), [[0.0, 1.25]])
    quarter = RealCamera(model=camera.model, depth_unit_m=0.00025)
    np.testing.assert_allclose(depth_to_m(np.array([[4000]], np.uint16), quarter), [[1.0]])
    with pytest.raises(ConfigError, match="8-bit depth"):
        depth_to_m(np.zeros((2, 2), np.uint8), camera)


@pytest.mark.parametrize("mistake", ["inverted pose", "millimetre depth"])
def test_a_calibration_that_misses_the_table_is_refused(mistake):
    camera = tilted()
    _rgb, depth, mask = render_scene(camera, TableScene(discs=DISCS))
    model = camera
    if mistake == "inverted pose":  # camera_from_world given as world_from_camera
        model = dataclasses.replace(camera, world_from_camera=np.linalg.inv(camera.world_from_camera))
    else:
        depth = depth * 1000.0  # depth_unit_m 1 for an image in millimetres
    images = RealImages(rgb=_rgb, depth_m=depth, mask=mask)
    check_table_plane(RealImages(rgb=_rgb, depth_m=render_scene(camera, TableScene())[1], mask=mask),
                      RealCamera(model=camera))  # the right calibration passes
    with pytest.raises(ConfigError, match="does not put the table at z = 0"):
        check_table_plane(images, RealCamera(model=model))
