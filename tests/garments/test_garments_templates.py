"""Garment templates: geometry, layers, keypoints, parameter regions, targets."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.camera import top_down_camera, world_to_pixel
from garmentfw.errors import ConfigError
from garmentfw.garments import (
    BACK,
    FRONT,
    SEAM,
    SPLITS,
    TEMPLATES,
    build_mesh,
    default_spec,
    sample_spec,
    target,
)
from garmentfw.types import GarmentCategory

CATEGORIES = [c.value for c in GarmentCategory]
KEYPOINTS = {
    "long_sleeve": 6, "tshirt": 6, "pants": 4, "skirt": 4, "towel": 4,
}


@pytest.mark.parametrize("category", CATEGORIES)
def test_garments_fit_the_table_and_the_camera(category: str) -> None:
    cam = top_down_camera()
    for split, index in (("train", 0), ("train", 1), ("test", 49)):
        mesh = build_mesh(sample_spec(category, split, index))
        xy = mesh.rest_positions[:, :2]
        assert np.abs(xy).max() < 0.70  # 1.53 m table, camera sees about +-0.72 m
        px = world_to_pixel(cam, mesh.rest_positions)
        assert px.min() >= 0 and px.max() <= 127
        assert np.allclose(0.5 * (xy.min(0) + xy.max(0)), 0.0, atol=1e-6)  # centred


def test_garments_default_long_sleeve_particle_count() -> None:
    mesh = build_mesh(default_spec("long_sleeve"))
    assert 1500 <= mesh.particle_count <= 2500
    fine = build_mesh(default_spec("long_sleeve", resolution_m=0.015))
    assert fine.particle_count > 1.5 * mesh.particle_count  # resolution is configurable


@pytest.mark.parametrize("category", ["long_sleeve", "tshirt", "pants", "skirt"])
def test_garments_two_layers_join_at_seams_only(category: str) -> None:
    mesh = build_mesh(default_spec(category))
    layer = mesh.layer
    assert (layer == BACK).sum() == (layer == FRONT).sum() > 0
    assert (layer == SEAM).sum() > 0
    # no triangle mixes the back and the front layer: they meet only at seam particles
    tri_layers = layer[mesh.triangles]
    assert not ((tri_layers == BACK).any(1) & (tri_layers == FRONT).any(1)).any()
    # canonical pose: front above back, seams in between
    z = mesh.rest_positions[:, 2]
    assert z[layer == FRONT].min() - z[layer == BACK].max() == pytest.approx(mesh.layer_gap_m)


def _open_at(mesh, point_uv) -> bool:
    """True when both layers have their own particle at the boundary point (an opening)."""
    d = np.linalg.norm(mesh.uv - np.asarray(point_uv), axis=1)
    near = np.flatnonzero(d < d.min() + 1e-6)
    return set(mesh.layer[near].tolist()) == {BACK, FRONT}


def test_garments_openings_are_open_and_sides_are_sewn() -> None:
    shirt = build_mesh(default_spec("long_sleeve"))
    lo, _hi = shirt.uv.min(0), shirt.uv.max(0)
    assert _open_at(shirt, (0.0, lo[1]))  # hem
    neck_y = shirt.uv[np.abs(shirt.uv[:, 0]) < 0.01, 1].max()
    assert _open_at(shirt, (0.0, neck_y))  # neck
    assert _open_at(shirt, shirt.keypoint_positions(shirt.rest_positions)["left_sleeve"][:2])
    body_x = 0.5 * shirt.spec.params["body_width"]
    assert not _open_at(shirt, (body_x, lo[1] + 0.1))  # side seam
    pants = build_mesh(default_spec("pants"))
    assert not _open_at(pants, (0.0, pants.uv[np.abs(pants.uv[:, 0]) < 1e-6, 1].min()))  # crotch
    towel = build_mesh(default_spec("towel"))
    assert set(np.unique(towel.layer)) == {BACK}


@pytest.mark.parametrize("category", CATEGORIES)
def test_garments_keypoints(category: str) -> None:
    mesh = build_mesh(default_spec(category))
    assert len(mesh.keypoints) == KEYPOINTS[category]
    kp = mesh.keypoint_positions(mesh.rest_positions)
    for name, idx in mesh.keypoints.items():
        assert 1 <= len(idx) <= 40
        if name.startswith("left"):
            assert kp[name][0] < -0.05
        if name.startswith("right"):
            assert kp[name][0] > 0.05
        if "bottom" in name:
            assert kp[name][1] < 0


def test_garments_flat_area_analytic() -> None:
    towel = build_mesh(default_spec("towel"))
    p = towel.spec.params
    assert towel.flat_area_m2 == pytest.approx(p["width"] * p["height"], rel=1e-9)
    skirt = build_mesh(default_spec("skirt"))
    p = skirt.spec.params
    trapezoid = 0.5 * (p["waist_width"] + p["hem_width"]) * p["length"]
    assert skirt.flat_area_m2 == pytest.approx(trapezoid, rel=1e-9)


@pytest.mark.parametrize("category", CATEGORIES)
def test_garments_target_mask_matches_area(category: str) -> None:
    cam = top_down_camera()
    mesh = build_mesh(default_spec(category))
    goal = target(mesh, cam)
    # pixel footprint at the table: 2 * 2 m * tan(fov / 2) / 128 pixels
    pixel_m = 2.0 * 2.0 * np.tan(np.radians(39.6) / 2) / 128
    assert goal.mask.sum() * pixel_m**2 == pytest.approx(mesh.flat_area_m2, rel=0.06)
    for name, px in goal.keypoints_pixel.items():
        r, c = np.round(px).astype(int)
        window = goal.mask[max(r - 2, 0): r + 3, max(c - 2, 0): c + 3]
        assert window.any(), name  # keypoints lie on the garment
    assert goal.flat_area_m2 == mesh.flat_area_m2


@pytest.mark.parametrize("category", CATEGORIES)
def test_garments_train_and_test_regions(category: str) -> None:
    tpl = TEMPLATES[GarmentCategory(category)]
    rng = tpl.params[tpl.split_param]
    train = [sample_spec(category, "train", i) for i in range(2000)]
    shapes = {tuple(round(v, 9) for v in s.params.values()) for s in train}
    assert len(shapes) == 2000
    cut = rng.low + SPLITS["train"][1] * (rng.high - rng.low)
    assert max(s.params[tpl.split_param] for s in train) <= cut
    test = [sample_spec(category, "test", i) for i in range(50)]
    assert min(s.params[tpl.split_param] for s in test) > cut
    assert sample_spec(category, "test", 7).params == test[7].params  # deterministic


def test_garments_errors_say_what_to_do() -> None:
    with pytest.raises(ConfigError, match="known garment templates: long_sleeve"):
        sample_spec("dress", "train", 0)
    with pytest.raises(ConfigError, match="split"):
        sample_spec("towel", "validation", 0)
    with pytest.raises(ConfigError, match="out of range"):
        sample_spec("towel", "test", 50)
