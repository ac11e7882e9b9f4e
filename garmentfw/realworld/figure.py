"""The picture of one real-world decision: camera image, top-down view, value map.

Three panels: the real camera's image with the garment outline and the action projected back
into it; the warped top-down view the policy saw (holes that became bare table hatched); the
chosen transform's masked value map (:attr:`SpatialChoice.value_map`, in the top-down frame)
over that view, with the action. Pick points are green, places red (an arrow from the pick),
as in ``garmentfw spatial show``. matplotlib is imported inside :func:`decision_figure`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.realworld.decision import RealDecision
from garmentfw.realworld.images import RealImages
from garmentfw.types import PrimitiveAction, PrimitiveKind

__all__ = ["decision_figure"]


def _draw(axis: Any, kind: PrimitiveKind, picks: np.ndarray, places: np.ndarray | None) -> None:
    """Draw an action's (row, col) points on an image axis."""
    if kind is PrimitiveKind.FLING:
        axis.plot(picks[:, 1], picks[:, 0], "-o", color="lime", markersize=5, linewidth=1.5)
        return
    axis.plot(picks[:, 1], picks[:, 0], "o", color="lime", markersize=5)
    for pick, place in zip(picks, places if places is not None else [], strict=False):
        axis.annotate("", xy=(place[1], place[0]), xytext=(pick[1], pick[0]),
                      arrowprops={"arrowstyle": "->", "color": "red", "linewidth": 1.5})


def _image_points(decision: RealDecision, action: PrimitiveAction
                  ) -> tuple[np.ndarray, np.ndarray | None]:
    model = decision.camera.model  # the undistorted image the panel shows
    picks = world_to_pixel(model, np.asarray(action.picks_world, np.float64))
    places = (None if action.places_world is None
              else world_to_pixel(model, np.asarray(action.places_world, np.float64)))
    return picks, places


def decision_figure(decision: RealDecision, images: RealImages, out: Path | str | BinaryIO) -> None:
    """Write the picture of ``decision`` (made on ``images``) as PNG to a path or binary file."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    action, view = decision.action, decision.view
    top_picks = np.asarray(action.picks_pixel if action.picks_pixel is not None
                           else world_to_pixel(view.camera, action.picks_world), np.float64)
    top_places = None
    if action.places_world is not None:
        top_places = np.asarray(action.places_pixel if action.places_pixel is not None
                                else world_to_pixel(view.camera, action.places_world), np.float64)
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.6), dpi=100,
                             gridspec_kw={"width_ratios": [1.4, 1, 1.2]})
    shown = "camera image" + (" (undistorted)" if decision.camera.distorted else "")
    axes[0].imshow(images.rgb, interpolation="nearest")
    axes[0].contour(images.mask, levels=[0.5], colors="yellow", linewidths=0.8)
    _draw(axes[0], action.kind, *_image_points(decision, action))
    axes[0].set_title(f"{shown}: garment mask (yellow), action", fontsize=9)
    axes[1].imshow(view.rgb, interpolation="nearest")
    axes[1].contour(view.mask, levels=[0.5], colors="yellow", linewidths=0.8)
    if view.unseen.any():
        axes[1].contourf(view.unseen, levels=[0.5, 1.5], colors="none", hatches=["///"])
    _draw(axes[1], action.kind, top_picks, top_places)
    axes[1].set_title(f"top-down view {view.camera.width} x {view.camera.height} (hatched: "
                      f"not seen, {int(view.unseen.sum())} px)", fontsize=9)
    axes[2].imshow(view.rgb, interpolation="nearest", alpha=0.45)
    choice = action.choice
    if choice is not None and choice.value_map is not None:
        values = np.where(np.isfinite(choice.value_map), choice.value_map, np.nan)
        if np.isfinite(values).any():
            image = axes[2].imshow(values, cmap="viridis", interpolation="nearest", alpha=0.85)
            fig.colorbar(image, ax=axes[2], fraction=0.046, pad=0.03, label="predicted value")
        value = f"value {choice.value:.4f}, " if choice.value is not None else ""
        title = (f"masked {action.kind.value} value map: {value}transform {choice.transform_index} "
                 f"(rot {np.degrees(choice.rotation_rad):.0f} deg, scale {choice.scale:g})")
    else:
        title = f"{action.kind.value} (the policy gives no value map)"
    _draw(axes[2], action.kind, top_picks, top_places)
    axes[2].set_title(title, fontsize=9)
    for axis in axes:
        axis.set_axis_off()
    fig.tight_layout()
    try:
        fig.savefig(out, format="png")
    finally:
        plt.close(fig)
