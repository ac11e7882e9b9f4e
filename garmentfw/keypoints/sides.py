"""Left and right, consistently: a garment's keypoint pairs named by the side they lie on.

A garment lying face down shows its left side where a face-up one shows its right, so the
image alone cannot tell the template's ``left_`` from its ``right_``. Labels and detections
are therefore named by geometry, not by the template: with the garment's up direction from the
midpoint of its bottom keypoints to the midpoint of its top ones (shoulders, or waist), the
keypoint of each ``left_``/``right_`` pair that lies to the right of that direction, seen from
above the table (the template's right in its canonical pose), is ``right_``. Both the training
labels and the detector's output go through :func:`name_by_side`, so the network never sees
two names for one appearance, and a folder gets pairs whose sides agree with the garment's
shape as it lies.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

__all__ = ["TOPS", "name_by_side"]

TOPS = ("shoulder", "waist")
"""Keypoint names (after ``left_`` / ``right_``) that mark a garment's top; ``bottom`` is the bottom."""


def _mid(points: Mapping[str, np.ndarray], part: str) -> np.ndarray | None:
    pair = [points.get(f"{side}_{part}") for side in ("left", "right")]
    if any(p is None for p in pair):
        return None
    return 0.5 * (np.asarray(pair[0], np.float64)[:2] + np.asarray(pair[1], np.float64)[:2])


def name_by_side(points_xy: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The same points with each ``left_``/``right_`` pair named by its side (world x, y).

    Points are in a right-handed frame seen from above (world metres, or any such frame).
    Without a top and a bottom pair the names are kept.
    """
    out = {k: np.asarray(v, np.float64) for k, v in points_xy.items()}
    top = next((m for m in (_mid(out, t) for t in TOPS) if m is not None), None)
    bottom = _mid(out, "bottom")
    if top is None or bottom is None:
        return out
    up = top - bottom
    for part in {k.split("_", 1)[1] for k in out if k.startswith(("left_", "right_"))}:
        left, right = out.get(f"left_{part}"), out.get(f"right_{part}")
        if left is None or right is None:
            continue
        across = right[:2] - left[:2]
        if up[0] * across[1] - up[1] * across[0] > 0:  # "right" lies left of up: swap
            out[f"left_{part}"], out[f"right_{part}"] = right, left
    return out
