"""Gaussian heatmap targets of keypoints and their sub-pixel peaks (NumPy; no torch).

A keypoint at pixel ``(row, col)`` is the target map ``exp(-d^2 / (2 sigma^2))`` (1 at the
keypoint, ``d`` the pixel distance). A keypoint outside the image has an all-zero map. The
peak of a predicted map is its argmax refined to sub-pixel by a parabola through the argmax
and its two neighbours along each axis; its confidence is the map's value there (the sigmoid
of the network's logit, 0-1).
"""

from __future__ import annotations

import numpy as np

__all__ = ["gaussian_heatmaps", "heatmap_peaks"]


def gaussian_heatmaps(keypoints_px: np.ndarray, shape: tuple[int, int], sigma_px: float) -> np.ndarray:
    """(K, H, W) float32 targets of (K, 2) keypoints (row, col), pixels; NaN rows give zeros."""
    height, width = shape
    rows = np.arange(height, dtype=np.float32)[:, None]
    cols = np.arange(width, dtype=np.float32)[None, :]
    out = np.zeros((len(keypoints_px), height, width), np.float32)
    for k, (row, col) in enumerate(np.asarray(keypoints_px, np.float64)):
        if not (np.isfinite(row) and np.isfinite(col)) or not (0 <= row < height and 0 <= col < width):
            continue
        d2 = (rows - row) ** 2 + (cols - col) ** 2
        out[k] = np.exp(-d2 / (2.0 * sigma_px**2))
    return out


def _refine(values: np.ndarray, i: int) -> float:
    """Sub-pixel offset in [-0.5, 0.5] of a maximum at ``i`` from the parabola through i-1, i, i+1."""
    if i <= 0 or i >= len(values) - 1:
        return 0.0
    left, centre, right = float(values[i - 1]), float(values[i]), float(values[i + 1])
    curvature = left - 2.0 * centre + right
    if curvature >= 0.0:
        return 0.0
    return float(np.clip(0.5 * (left - right) / curvature, -0.5, 0.5))


def heatmap_peaks(heatmaps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(K, 2) sub-pixel peaks (row, col) and (K,) confidences of (K, H, W) maps."""
    maps = np.asarray(heatmaps, np.float64)
    peaks = np.zeros((len(maps), 2))
    confidence = np.zeros(len(maps))
    for k, heat in enumerate(maps):
        row, col = (int(i) for i in np.unravel_index(int(np.argmax(heat)), heat.shape))
        peaks[k] = (row + _refine(heat[:, col], row), col + _refine(heat[row, :], col))
        confidence[k] = heat[row, col]
    return peaks, confidence
