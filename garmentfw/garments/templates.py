"""Parametric flat patterns of the five garment categories.

Every template is centred later; here the pattern's hem (bottom) lies at ``y = 0`` and the
garment's top (neck, waist) points to ``+y``, which is the top of the observation image. *Left*
means the ``-x`` side, the left of the image. All lengths are metres, angles radians.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from garmentfw.garments.mesh import SheetBuilder, divisions, polyline
from garmentfw.types import GarmentCategory

__all__ = ["TEMPLATES", "ParamRange", "Pattern", "Template"]


@dataclass(frozen=True)
class ParamRange:
    """The documented range of one template parameter."""

    low: float
    """Smallest value (metres or radians)."""
    high: float
    """Largest value."""
    doc: str
    """What the parameter is."""


@dataclass(frozen=True, eq=False)
class Pattern:
    """A flat 2D pattern: sheet, openings and keypoint anchors."""

    points: np.ndarray
    """(n, 2) sheet nodes, metres."""
    triangles: np.ndarray
    """(m, 3) counter-clockwise triangles."""
    open_nodes: np.ndarray | None
    """Boundary node ids on openings, or None for a single-layer garment."""
    anchors: Mapping[str, np.ndarray]
    """Keypoint name -> (2,) anchor point on the pattern, metres."""


@dataclass(frozen=True)
class Template:
    """A garment template: parameter ranges, the split parameter and the pattern builder."""

    category: GarmentCategory | str
    """Category it builds (a built-in one, or the name a plugin registers it under)."""
    params: Mapping[str, ParamRange]
    """Parameter name -> range."""
    split_param: str
    """Parameter whose upper 15 % of the range is the held-out test region (train: lower 80 %)."""
    build: Callable[[Mapping[str, float], float], Pattern]
    """(params, resolution_m) -> pattern."""
    keypoint_names: tuple[str, ...]
    """Names of the keypoints, in a stable order."""


def _line(a: np.ndarray, b: np.ndarray, count: int) -> np.ndarray:
    return polyline(np.array([a, b], dtype=np.float64), count)


def _interior(ids: np.ndarray) -> np.ndarray:
    """Ids of a side without its two end nodes (the ends belong to the adjoining seams)."""
    return np.asarray(ids)[1:-1]


def _shirt(p: Mapping[str, float], h: float) -> Pattern:
    bw, bl = p["body_width"], p["body_length"]
    sl, sw, cw = p["sleeve_length"], p["sleeve_width"], p["cuff_width"]
    angle, nw, nd, drop = p["sleeve_angle"], p["neck_width"], p["neck_depth"], p["shoulder_drop"]
    x = 0.5 * bw
    ys = bl - drop  # shoulder point height
    ya = ys - sw  # armpit height
    sb = SheetBuilder()
    nx = 2 * divisions(x, h)
    ny_low, ny_up = divisions(ya, h), divisions(sw, h)
    hem_l, hem_r = np.array([-x, 0.0]), np.array([x, 0.0])
    arm_l, arm_r = np.array([-x, ya]), np.array([x, ya])
    sh_l, sh_r = np.array([-x, ys]), np.array([x, ys])
    lower = sb.block(_line(hem_l, hem_r, nx), _line(arm_l, arm_r, nx),
                     _line(hem_l, arm_l, ny_low), _line(hem_r, arm_r, ny_low))
    # neckline: shoulders rise to the neck corners, the neck dips by neck_depth
    k = np.linspace(-1.0, 1.0, 17)
    neck = np.column_stack([0.5 * nw * k, bl - nd * (1.0 - k**2)])
    top_curve = polyline(np.vstack([sh_l, neck, sh_r]), nx)
    upper = sb.block(_line(arm_l, arm_r, nx), top_curve, _line(arm_l, sh_l, ny_up),
                     _line(arm_r, sh_r, ny_up), shared={"bottom": lower[:, -1]})
    ns = divisions(sl, h)
    cuffs, ends = [], {}
    for sign in (1.0, -1.0):
        d = np.array([sign * math.cos(angle), -math.sin(angle)])
        n = np.array([sign * math.sin(angle), math.cos(angle)])  # towards the shoulder side
        centre = 0.5 * (arm_r + sh_r) * np.array([sign, 1.0]) + d * sl
        cuff_lo, cuff_hi = centre - 0.5 * cw * n, centre + 0.5 * cw * n
        a, s = (arm_r, sh_r) if sign > 0 else (arm_l, sh_l)
        side = upper[-1, :] if sign > 0 else upper[0, :]
        if sign > 0:
            ids = sb.block(_line(a, cuff_lo, ns), _line(s, cuff_hi, ns), _line(a, s, ny_up),
                           _line(cuff_lo, cuff_hi, ny_up), shared={"left": side})
            cuffs.append(ids[-1, :])
        else:  # mirrored: the cuff is the block's left side
            ids = sb.block(_line(cuff_lo, a, ns), _line(cuff_hi, s, ns),
                           _line(cuff_lo, cuff_hi, ny_up), _line(a, s, ny_up),
                           shared={"right": side})
            cuffs.append(ids[0, :])
        ends["right_sleeve" if sign > 0 else "left_sleeve"] = centre
    points, tris = sb.sheet()
    top_ids = upper[:, -1]
    neck_open = top_ids[np.abs(points[top_ids, 0]) < 0.5 * nw - 1e-9]
    open_nodes = np.concatenate([_interior(lower[:, 0]), neck_open] + [_interior(c) for c in cuffs])
    anchors = {
        **ends,
        "left_shoulder": sh_l, "right_shoulder": sh_r,
        "left_bottom": hem_l, "right_bottom": hem_r,
    }
    return Pattern(points, tris, open_nodes, anchors)


def _pants(p: Mapping[str, float], h: float) -> Pattern:
    ww, length, rise = p["waist_width"], p["length"], p["rise"]
    hem, gap, hip = p["hem_width"], p["leg_gap"], p["waist_width"] * p["hip_ratio"]
    yc = length - rise
    sb = SheetBuilder()
    half = divisions(0.5 * hip, h)
    nx = 2 * half
    wl, wr = np.array([-0.5 * ww, length]), np.array([0.5 * ww, length])
    hl, hr, crotch = np.array([-0.5 * hip, yc]), np.array([0.5 * hip, yc]), np.array([0.0, yc])
    hip_ids = sb.block(_line(hl, hr, nx), _line(wl, wr, nx), _line(hl, wl, divisions(rise, h)),
                       _line(hr, wr, divisions(rise, h)))
    ny = divisions(yc, h)
    out_l, in_l = np.array([-0.5 * gap - hem, 0.0]), np.array([-0.5 * gap, 0.0])
    out_r, in_r = np.array([0.5 * gap + hem, 0.0]), np.array([0.5 * gap, 0.0])
    left = sb.block(_line(out_l, in_l, half), _line(hl, crotch, half), _line(out_l, hl, ny),
                    _line(in_l, crotch, ny), shared={"top": hip_ids[: half + 1, 0]})
    right = sb.block(_line(in_r, out_r, half), _line(crotch, hr, half), _line(in_r, crotch, ny),
                     _line(out_r, hr, ny), shared={"top": hip_ids[half:, 0]})
    points, tris = sb.sheet()
    open_nodes = np.concatenate([_interior(hip_ids[:, -1]), _interior(left[:, 0]),
                                 _interior(right[:, 0])])
    anchors = {"left_waist": wl, "right_waist": wr, "left_bottom": out_l, "right_bottom": out_r}
    return Pattern(points, tris, open_nodes, anchors)


def _skirt(p: Mapping[str, float], h: float) -> Pattern:
    ww, hw, length = p["waist_width"], p["hem_width"], p["length"]
    nx, ny = 2 * divisions(0.25 * (ww + hw), h), divisions(length, h)
    bl, br = np.array([-0.5 * hw, 0.0]), np.array([0.5 * hw, 0.0])
    tl, tr = np.array([-0.5 * ww, length]), np.array([0.5 * ww, length])
    sb = SheetBuilder()
    ids = sb.block(_line(bl, br, nx), _line(tl, tr, nx), _line(bl, tl, ny), _line(br, tr, ny))
    points, tris = sb.sheet()
    open_nodes = np.concatenate([_interior(ids[:, 0]), _interior(ids[:, -1])])
    anchors = {"left_waist": tl, "right_waist": tr, "left_bottom": bl, "right_bottom": br}
    return Pattern(points, tris, open_nodes, anchors)


def _towel(p: Mapping[str, float], h: float) -> Pattern:
    w, ht = p["width"], p["height"]
    bl, br, tl, tr = (np.array(v) for v in ([-w / 2, 0.0], [w / 2, 0.0], [-w / 2, ht], [w / 2, ht]))
    sb = SheetBuilder()
    nx, ny = divisions(w, h), divisions(ht, h)
    sb.block(_line(bl, br, nx), _line(tl, tr, nx), _line(bl, tl, ny), _line(br, tr, ny))
    points, tris = sb.sheet()
    anchors = {"top_left": tl, "top_right": tr, "bottom_left": bl, "bottom_right": br}
    return Pattern(points, tris, None, anchors)


_SHIRT_KEYS = ("left_sleeve", "right_sleeve", "left_shoulder", "right_shoulder",
               "left_bottom", "right_bottom")
_LOWER_KEYS = ("left_waist", "right_waist", "left_bottom", "right_bottom")


def _shirt_params(sleeve: tuple[float, float], cuff: tuple[float, float],
                  angle: tuple[float, float]) -> dict[str, ParamRange]:
    return {
        "body_width": ParamRange(0.40, 0.54, "chest width of the flat body, m"),
        "body_length": ParamRange(0.52, 0.70, "hem to neck-corner height, m"),
        "sleeve_length": ParamRange(*sleeve, "armhole centre to cuff centre, m"),
        "sleeve_width": ParamRange(0.16, 0.22, "armhole length (armpit to shoulder point), m"),
        "cuff_width": ParamRange(*cuff, "width of the cuff opening, m"),
        "sleeve_angle": ParamRange(*angle, "sleeve direction below the horizontal, rad"),
        "neck_width": ParamRange(0.14, 0.20, "width of the neck opening, m"),
        "neck_depth": ParamRange(0.03, 0.08, "depth of the neckline below the neck corners, m"),
        "shoulder_drop": ParamRange(0.02, 0.06, "drop from neck corner to shoulder point, m"),
    }


TEMPLATES: Mapping[GarmentCategory, Template] = {
    GarmentCategory.LONG_SLEEVE: Template(
        GarmentCategory.LONG_SLEEVE,
        _shirt_params((0.32, 0.46), (0.09, 0.13), (0.55, 1.00)),
        "sleeve_length", _shirt, _SHIRT_KEYS),
    GarmentCategory.TSHIRT: Template(
        GarmentCategory.TSHIRT,
        _shirt_params((0.12, 0.22), (0.13, 0.18), (0.40, 0.90)),
        "sleeve_length", _shirt, _SHIRT_KEYS),
    GarmentCategory.PANTS: Template(
        GarmentCategory.PANTS,
        {
            "waist_width": ParamRange(0.32, 0.44, "width of the flat waist, m"),
            "hip_ratio": ParamRange(1.00, 1.15, "hip width at the crotch / waist width"),
            "length": ParamRange(0.80, 1.05, "waist to hem, m"),
            "rise": ParamRange(0.22, 0.30, "waist to crotch, m"),
            "hem_width": ParamRange(0.14, 0.22, "width of one leg opening, m"),
            "leg_gap": ParamRange(0.02, 0.16, "gap between the two hems, m"),
        },
        "length", _pants, _LOWER_KEYS),
    GarmentCategory.SKIRT: Template(
        GarmentCategory.SKIRT,
        {
            "waist_width": ParamRange(0.30, 0.42, "width of the flat waist, m"),
            "hem_width": ParamRange(0.45, 0.80, "width of the flat hem, m"),
            "length": ParamRange(0.40, 0.65, "waist to hem, m"),
        },
        "hem_width", _skirt, _LOWER_KEYS),
    GarmentCategory.TOWEL: Template(
        GarmentCategory.TOWEL,
        {
            "width": ParamRange(0.40, 0.75, "side along x, m"),
            "height": ParamRange(0.30, 0.55, "side along y, m"),
        },
        "width", _towel, ("top_left", "top_right", "bottom_left", "bottom_right")),
}
"""Category -> template."""
