"""Rotation and scale augmentation that moves the keypoint labels with the image.

One similarity transform about the image centre (``rotation_rad`` counter-clockwise as the
image is displayed, ``scale`` > 1 enlarges) is applied to the image with ``cv2.warpAffine``
(bilinear, zero border) and to the (row, col) labels with the same 2 x 3 matrix, so a label
stays on the same garment point (tested to well under a pixel).
"""

from __future__ import annotations

import cv2
import numpy as np

__all__ = ["augment", "similarity"]


def similarity(shape: tuple[int, int], rotation_rad: float, scale: float) -> np.ndarray:
    """(2, 3) matrix mapping (x = col, y = row) pixels of the input to the output."""
    height, width = shape
    centre = ((width - 1) / 2.0, (height - 1) / 2.0)
    return cv2.getRotationMatrix2D(centre, float(np.degrees(rotation_rad)), float(scale))


def augment(image: np.ndarray, keypoints_px: np.ndarray, rotation_rad: float, scale: float
            ) -> tuple[np.ndarray, np.ndarray]:
    """The image (H, W[, C]) and its (K, 2) (row, col) labels under one rotation and scale.

    Labels that leave the image keep their coordinates (outside [0, H) x [0, W)); their
    heatmaps are then empty (:func:`garmentfw_deeplab_keypoints.heatmaps.gaussian_heatmaps`).
    """
    height, width = image.shape[:2]
    matrix = similarity((height, width), rotation_rad, scale)
    warped = cv2.warpAffine(image, matrix, (width, height), flags=cv2.INTER_LINEAR,
                            borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    points = np.asarray(keypoints_px, np.float64)
    xy1 = np.stack([points[:, 1], points[:, 0], np.ones(len(points))], 1)
    moved = xy1 @ matrix.T
    return warped, np.stack([moved[:, 1], moved[:, 0]], 1)
