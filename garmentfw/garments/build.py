"""Build a garment mesh from a spec, sample specs from the train/test regions, make targets."""

from __future__ import annotations

import dataclasses
import functools
import zlib
from collections.abc import Mapping

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.errors import ConfigError
from garmentfw.garments.mesh import GarmentMesh, layered, sheet_area
from garmentfw.garments.raster import rasterize_triangles
from garmentfw.garments.templates import TEMPLATES, Template
from garmentfw.types import CameraModel, GarmentCategory, GarmentSpec, GarmentTarget, Split
from garmentfw.validation import parse_choice

__all__ = [
    "DEFAULT_LAYER_GAP_M",
    "SPLITS",
    "TEST_SHAPES",
    "build_mesh",
    "default_spec",
    "parse_split",
    "sample_spec",
    "target",
    "template",
]

DEFAULT_LAYER_GAP_M = 0.015
"""Gap between front and back layer in the flat pose, metres (= the solver's contact distance)."""
SPLITS = {Split.TRAIN: (0.0, 0.80), Split.TEST: (0.85, 1.0)}
"""Split -> interval of the normalised split parameter (the rest of the range is unused)."""
TEST_SHAPES = 50
"""Number of held-out ("unseen") shapes per category."""
KEYPOINT_RADIUS_M = 0.03
"""Radius of a keypoint's particle group around its anchor, metres (at least 1.6 resolutions)."""


def template(category: GarmentCategory | str) -> Template:
    """The template registered under ``category`` (the garments hook: built-in or a plugin's).

    Raises:
        ConfigError: No garment template of that name (the message lists the known ones), or the
            registered component has no ``template``.

    """
    from garmentfw.registry import ComponentKind, get

    entry = get(ComponentKind.GARMENT, str(category))
    found = getattr(entry.factory.build(), "template", None)
    if not isinstance(found, Template):
        raise ConfigError(f"garment template '{entry.name}' from {entry.distribution} has no "
                          "`template` (a garmentfw.garments.Template); see docs/garments.md")
    return found


def builtin_template(category: GarmentCategory | str) -> Template:
    """The shipped template of a built-in category (what the built-in registrations build).

    Raises:
        ConfigError: Not a built-in category.

    """
    try:
        return TEMPLATES[GarmentCategory(category)]
    except ValueError:
        known = ", ".join(c.value for c in TEMPLATES)
        raise ConfigError(f"unknown built-in garment category {category!r}; known: {known}") from None


def parse_category(name: str) -> GarmentCategory | str:
    """``name`` as a built-in :class:`GarmentCategory` when it is one, else the name itself."""
    return GarmentCategory(name) if name in GarmentCategory._value2member_map_ else name


def parse_split(split: Split | str) -> Split:
    """``split`` as a :class:`Split` (ConfigError lists the known ones)."""
    return parse_choice(Split, split, "split")


def default_spec(category: GarmentCategory | str, *, resolution_m: float = 0.02) -> GarmentSpec:
    """The spec at the centre of the training region (the "default" garment of a category)."""
    tpl = template(category)
    lo, hi = SPLITS[Split.TRAIN]
    params = {}
    for name, rng in tpl.params.items():
        u = 0.5 * (lo + hi) if name == tpl.split_param else 0.5
        params[name] = rng.low + u * (rng.high - rng.low)
    return GarmentSpec(category=tpl.category, shape_id=f"{tpl.category!s}/default",
                       params=params, split=Split.TRAIN, resolution_m=resolution_m)


def sample_spec(
    category: GarmentCategory | str, split: Split | str, index: int, *, resolution_m: float = 0.02
) -> GarmentSpec:
    """The ``index``-th shape of a split, deterministic from (category, split, index).

    Train shapes draw the split parameter from the lower 80 % of its range, test shapes from the
    upper 15 %; the other parameters are uniform over their whole range.

    Raises:
        ConfigError: Unknown split, or a test index outside ``[0, TEST_SHAPES)``.

    """
    tpl = template(category)
    split = parse_split(split)
    if index < 0 or (split is Split.TEST and index >= TEST_SHAPES):
        raise ConfigError(f"{split} shape index {index} out of range (test has {TEST_SHAPES})")
    key = zlib.crc32(f"{tpl.category!s}/{split}".encode())
    rng = np.random.default_rng([key, index])
    lo, hi = SPLITS[split]
    params = {}
    for name, prange in tpl.params.items():
        u = rng.uniform(lo, hi) if name == tpl.split_param else rng.uniform()
        params[name] = float(prange.low + u * (prange.high - prange.low))
    return GarmentSpec(category=tpl.category, shape_id=f"{tpl.category!s}/{split}/{index:05d}",
                       params=params, split=split, resolution_m=resolution_m)


def build_mesh(spec: GarmentSpec, *, layer_gap_m: float = DEFAULT_LAYER_GAP_M) -> GarmentMesh:
    """Mesh a garment in its canonical flat pose (centred at the origin, resting on the table).

    Args:
        spec: Category, template parameters (missing ones take the range centre) and resolution.
        layer_gap_m: Vertical distance between the front and back layer, metres.

    Raises:
        ConfigError: Unknown category or parameter, or a resolution outside [0.005, 0.1] m.

    """
    tpl = template(spec.category)
    unknown = set(spec.params) - set(tpl.params)
    if unknown:
        raise ConfigError(f"unknown {tpl.category!s} parameters {sorted(unknown)}; "
                          f"known: {sorted(tpl.params)}")
    if not 0.005 <= spec.resolution_m <= 0.1:
        raise ConfigError(f"resolution_m={spec.resolution_m} outside [0.005, 0.1] m")
    params = {n: float(spec.params.get(n, 0.5 * (r.low + r.high))) for n, r in tpl.params.items()}
    key = (str(tpl.category), tuple(sorted(params.items())), spec.resolution_m, layer_gap_m)
    return dataclasses.replace(_build_cached(key), spec=spec)


@functools.lru_cache(maxsize=64)
def _build_cached(key: tuple) -> GarmentMesh:
    category, items, resolution, gap = key
    tpl = template(category)
    pattern = tpl.build(dict(items), resolution)
    lo, hi = pattern.points.min(axis=0), pattern.points.max(axis=0)
    centre = 0.5 * (lo + hi)
    points = pattern.points - centre
    pos, tris, layer, uv = layered(points, pattern.triangles, pattern.open_nodes, layer_gap_m=gap)
    radius = max(KEYPOINT_RADIUS_M, 1.6 * resolution)
    groups = {}
    for name in tpl.keypoint_names:
        d = np.linalg.norm(uv - (pattern.anchors[name] - centre), axis=1)
        groups[name] = np.flatnonzero(d <= max(radius, float(d.min()) + 1e-9)).astype(np.int32)
    return GarmentMesh(
        category=tpl.category,
        spec=GarmentSpec(category=tpl.category, shape_id="", params=dict(items),
                         resolution_m=resolution),
        rest_positions=pos.astype(np.float32),
        triangles=tris.astype(np.int32),
        layer=layer,
        uv=uv.astype(np.float32),
        keypoints=groups,
        flat_area_m2=sheet_area(points, pattern.triangles),
        layer_gap_m=gap,
    )


def target(mesh: GarmentMesh, camera: CameraModel, *,
           positions: np.ndarray | None = None) -> GarmentTarget:
    """The goal state of a garment as ``camera`` sees it.

    Args:
        mesh: The garment.
        camera: Observation camera (e.g. :func:`garmentfw.camera.top_down_camera`).
        positions: (N, 3) goal particle positions, metres; the canonical flat pose by default.

    """
    pos = mesh.rest_positions if positions is None else np.asarray(positions, np.float32)
    pixels = world_to_pixel(camera, pos)
    mask = rasterize_triangles(pixels, mesh.triangles, (camera.height, camera.width))
    kp_world: Mapping[str, np.ndarray] = mesh.keypoint_positions(pos)
    kp_pixel = {n: world_to_pixel(camera, p) for n, p in kp_world.items()}
    return GarmentTarget(mask=mask, particle_positions=pos.copy(), keypoints_world=kp_world,
                         keypoints_pixel=kp_pixel, flat_area_m2=mesh.flat_area_m2)
