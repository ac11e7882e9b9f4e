"""Gaussian heatmap targets of keypoints and their sub-pixel peaks (NumPy; no torch).

A keypoint at pixel ``(row, col)`` is the target map ``exp(-d^2 / (2 sigma^2))`` (1 at the
keypoint, ``d`` the pixel distance). A keypoint outside the image has an all-zero map. The
peak of a predicted map is the centroid of the map's values within ``window_px`` (16) pixels
of its argmax, the window moved onto the centroid and the centroid taken again until it
settles (mean shift, at most 5 times); its confidence is the map's value at the argmax (the sigmoid of the network's
logit, 0-1).

Why not the argmax itself: a DeepLabv3 head predicts on a grid 16 times coarser than its
input and upsamples bilinearly, and a bilinear surface has its maximum on a grid node, so the
argmax is quantised to 16 px; the values around it still place the keypoint within the cell.
"""

from __future__ import annotations

import numpy as np

__all__ = ["PEAK_ITERATIONS", "PEAK_WINDOW_PX", "gaussian_heatmaps", "heatmap_peaks"]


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


PEAK_WINDOW_PX = 16
"""Half-width (pixels) of the window around a map's argmax whose centroid is the peak: one
output-stride cell of the DeepLabv3 networks on each side."""


PEAK_ITERATIONS = 5
"""Re-centrings of the window at most (it stops once the centroid moves under 0.1 px)."""


def _centroid(heat: np.ndarray, centre: np.ndarray, window_px: int) -> np.ndarray:
    """Value-weighted centroid (row, col) of ``heat`` within ``window_px`` of ``centre``."""
    row, col = (round(float(c)) for c in centre)
    rows = slice(max(0, row - window_px), min(heat.shape[0], row + window_px + 1))
    cols = slice(max(0, col - window_px), min(heat.shape[1], col + window_px + 1))
    weights = heat[rows, cols]
    total = float(weights.sum())
    if total <= 0.0:
        return centre
    grid_r, grid_c = np.mgrid[rows, cols]
    return np.array([(weights * grid_r).sum(), (weights * grid_c).sum()]) / total


def heatmap_peaks(heatmaps: np.ndarray, window_px: int = PEAK_WINDOW_PX) -> tuple[np.ndarray, np.ndarray]:
    """(K, 2) sub-pixel peaks (row, col) and (K,) confidences of (K, H, W) maps (0-1 values)."""
    maps = np.asarray(heatmaps, np.float64)
    peaks = np.zeros((len(maps), 2))
    confidence = np.zeros(len(maps))
    for k, heat in enumerate(maps):
        start = np.array(np.unravel_index(int(np.argmax(heat)), heat.shape), np.float64)
        confidence[k] = heat[int(start[0]), int(start[1])]
        peak = start
        for _ in range(PEAK_ITERATIONS):
            moved = _centroid(heat, peak, window_px)
            done = float(np.abs(moved - peak).max()) < 0.1
            peak = moved
            if done:
                break
        peaks[k] = peak
    return peaks, confidence
