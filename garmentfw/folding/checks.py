"""Whether detected keypoints form the garment they name, before a fold acts on them.

:func:`implausible` compares the keypoints a fold step reads with the garment's canonical flat
target (:attr:`garmentfw.types.GarmentTarget.keypoints_world`):

- **lengths**: every distance between two of them within ``tolerance`` (a fraction) of the
  same distance on the target: a keypoint detected on the wrong part of a crumpled or folded
  garment moves some distance far off;
- **order**: the left-to-right directions of the left/right pairs among them (``left_X`` and
  ``right_X``) all point the same way: a detector that swapped the sides of one pair only
  would fold the garment across itself.

A garment turned over keeps its lengths and, named by where its sides lie, its order.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

import numpy as np

__all__ = ["LENGTH_TOLERANCE", "implausible"]

LENGTH_TOLERANCE = 0.35
"""Largest relative difference of a keypoint distance from the target's (dimensionless)."""


def implausible(keypoints: Mapping[str, np.ndarray], target: Mapping[str, np.ndarray],
                names: Sequence[str], *, tolerance: float = LENGTH_TOLERANCE) -> str | None:
    """Why the keypoints ``names`` (world metres) do not form the garment of ``target``; None if they do.

    Names missing from either mapping are not checked (a folder that needs them says so).
    """
    present = [n for n in names if n in keypoints and n in target]
    for a, b in itertools.combinations(present, 2):
        seen = float(np.linalg.norm(np.asarray(keypoints[a], float)[:2] - np.asarray(keypoints[b], float)[:2]))
        meant = float(np.linalg.norm(np.asarray(target[a], float)[:2] - np.asarray(target[b], float)[:2]))
        if meant > 1e-6 and abs(seen - meant) > tolerance * meant:
            return (f"implausible keypoints: {a} to {b} is {seen:.3f} m, the garment's {meant:.3f} m "
                    f"(more than {tolerance:.0%} off)")
    across = []
    for name in present:
        if name.startswith("left_") and (other := "right_" + name.removeprefix("left_")) in present:
            across.append((name.removeprefix("left_"),
                           np.asarray(keypoints[other], float)[:2] - np.asarray(keypoints[name], float)[:2]))
    for (part_a, a), (part_b, b) in itertools.combinations(across, 2):
        if float(a @ b) <= 0.0:
            return (f"implausible keypoints: the left and right {part_a} and {part_b} lie in "
                    "opposite orders (sides swapped)")
    return None
