"""A pick-and-place policy that pulls the outermost garment point outward."""

from __future__ import annotations

import numpy as np

from garmentfw.camera import pixel_to_world, world_to_pixel
from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind
from garmentfw_example_policy.config import StretchCornerConfig


class StretchCornerPolicy:
    """Picks the mask pixel farthest from the mask centroid and places it ``pull_m`` outward."""

    def __init__(self, config: StretchCornerConfig) -> None:
        self.config = config
        self._rng = np.random.default_rng(0)

    def reset(self, *, seed: int) -> None:
        """Start an episode."""
        self._rng = np.random.default_rng(seed)

    def act(self, observation: Observation) -> PrimitiveAction:
        """Choose the pick-and-place."""
        rows, cols = np.nonzero(observation.mask)
        h, w = observation.mask.shape
        if rows.size == 0:
            pick_px = np.array([(h - 1) / 2, (w - 1) / 2])
        else:
            pixels = np.stack([rows, cols], axis=1).astype(float)
            far = pixels[np.argmax(np.linalg.norm(pixels - pixels.mean(0), axis=1))]
            pick_px = np.clip(far + self._rng.normal(0, self.config.jitter_px, 2), 0, [h - 1, w - 1])
        camera = observation.camera
        pick = pixel_to_world(camera, pick_px[None])[0]
        centre = pixel_to_world(camera, np.array([[rows.mean(), cols.mean()]]))[0] if rows.size else pick
        direction = pick[:2] - centre[:2]
        direction /= max(float(np.linalg.norm(direction)), 1e-9)
        place = pick.copy()
        place[:2] += direction * self.config.pull_m
        return PrimitiveAction(
            kind=PrimitiveKind.PICK_PLACE,
            picks_world=pick[None], places_world=place[None],
            picks_pixel=pick_px[None], places_pixel=world_to_pixel(camera, place[None]),
        )
