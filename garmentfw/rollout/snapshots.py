"""Before/after pictures of every step, written beside the recording."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from garmentfw.core import EpisodeSink
from garmentfw.rollout.forwarding import ForwardingSink
from garmentfw.types import EpisodeMeta, StepRecord

__all__ = ["SnapshotSink", "step_picture"]

_PICK_BGR = (60, 220, 60)
_PLACE_BGR = (255, 120, 40)


def step_picture(step: StepRecord, *, scale: int = 3) -> np.ndarray:
    """A BGR image: the observation before (with the action drawn) beside the one after."""
    panels = []
    for observation, marks in ((step.before, True), (step.after, False)):
        rgb = observation.rgb
        image = cv2.resize(rgb[:, :, ::-1], (rgb.shape[1] * scale, rgb.shape[0] * scale),
                           interpolation=cv2.INTER_NEAREST)
        if marks and step.action.picks_pixel is not None:
            picks = np.asarray(step.action.picks_pixel) * scale
            places = step.action.places_pixel
            for i, (row, col) in enumerate(picks):
                centre = (int(col), int(row))
                cv2.circle(image, centre, 2 * scale, _PICK_BGR, -1)
                if places is not None:
                    target = (int(places[i][1] * scale), int(places[i][0] * scale))
                    cv2.arrowedLine(image, centre, target, _PLACE_BGR, max(1, scale // 2))
        panels.append(image)
    picture = np.concatenate(panels, axis=1)
    label = f"step {step.index}: {step.action.kind}"
    cv2.putText(picture, label, (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1)
    return picture


class SnapshotSink(ForwardingSink):
    """Writes ``<episode>_step<k>_<primitive>.png`` for each step, then forwards to ``inner``."""

    def __init__(self, inner: EpisodeSink | None, directory: Path) -> None:
        super().__init__(inner)
        self.directory = directory
        self._episode = ""

    def open(self, meta: EpisodeMeta, directory: Path) -> None:
        """Start an episode."""
        self._episode = meta.episode_id
        self.directory.mkdir(parents=True, exist_ok=True)
        super().open(meta, directory)

    def write(self, step: StepRecord) -> None:
        """Write the step's picture and forward the step."""
        path = self.directory / f"{self._episode}_step{step.index:02d}_{step.action.kind}.png"
        cv2.imwrite(str(path), step_picture(step))
        super().write(step)
