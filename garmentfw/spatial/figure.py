"""A picture of a transform set with its spatial action masks and a value map.

Like APS-Net's Figures 3, 12 and 13: one transform in detail (garment and workspace masks per
primitive, ``M_t``, the masked value map and the decoded action) above the whole set, every
transformed image tinted with its fling (green) and pick-and-place (blue) ``M_t``.
matplotlib is imported inside :func:`spatial_figure`.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.spatial.aom import shoulder_keypoints
from garmentfw.spatial.masks import ActionMasks, observation_masks
from garmentfw.spatial.select import select_action
from garmentfw.spatial.transforms import TransformSet
from garmentfw.spatial.warp import transform_observation
from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind

__all__ = ["oracle_values", "spatial_figure"]


def oracle_values(
    transforms: TransformSet, observation: Observation
) -> dict[PrimitiveKind, np.ndarray]:
    """Illustrative value maps from privileged shoulder keypoints (no trained network).

    Fling value: minus the summed pixel distance of the two grasps to the two shoulders (best
    pairing); pick-and-place value: minus the pick's distance to the keypoint farthest from its
    target, offset by -20 px so flings win when the shoulders are reachable.
    """
    height, width = transforms.image_size
    rows, cols = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
    grid = np.stack([rows, cols], -1).astype(np.float64)[None]
    k = np.arange(len(transforms))[:, None, None]
    camera = observation.camera
    state, target = observation.state, observation.target
    pixels = {n: world_to_pixel(camera, p) for n, p in (state.keypoints if state else {}).items()}
    shoulders = shoulder_keypoints(pixels)
    w = transforms.fling_half_width_px
    left = transforms.to_original(k, grid + [0.0, -w])
    right = transforms.to_original(k, grid + [0.0, w])
    if shoulders is None:
        fling = np.zeros((len(transforms), height, width))
    else:
        straight = np.linalg.norm(left - shoulders[0], axis=-1) + np.linalg.norm(
            right - shoulders[1], axis=-1
        )
        crossed = np.linalg.norm(left - shoulders[1], axis=-1) + np.linalg.norm(
            right - shoulders[0], axis=-1
        )
        fling = -np.minimum(straight, crossed)
    pick = transforms.to_original(k, grid)
    if state and target and state.keypoints:
        errors = {n: np.linalg.norm(state.keypoints[n] - target.keypoints_world[n]) for n in pixels}
        worst = pixels[max(errors, key=errors.get)]  # type: ignore[arg-type]
        pick_place = -np.linalg.norm(pick - worst, axis=-1) - 20.0
    else:
        pick_place = np.zeros_like(fling) - 20.0
    return {
        PrimitiveKind.FLING: fling.astype(np.float32),
        PrimitiveKind.PICK_PLACE: pick_place.astype(np.float32),
    }


def _tint(rgb: np.ndarray, fling: np.ndarray, pick_place: np.ndarray) -> np.ndarray:
    out = rgb.astype(np.float32) * 0.55
    out[pick_place] = out[pick_place] * 0.5 + np.array([40, 90, 255]) * 0.5
    out[fling] = out[fling] * 0.4 + np.array([40, 230, 60]) * 0.6
    return out.clip(0, 255).astype(np.uint8)


def spatial_figure(
    transforms: TransformSet,
    observation: Observation,
    out: Path | str,
    *,
    masks: ActionMasks | None = None,
    values: dict[PrimitiveKind, np.ndarray] | None = None,
    detail_index: int | None = None,
    reach_m: float | None = None,
) -> PrimitiveAction:
    """Write the picture to ``out`` (PNG) and return the action selected on ``values``.

    Args:
        transforms: The transform set.
        observation: The observation.
        out: Output path.
        masks: Precomputed masks (else those of the observation, :func:`observation_masks`).
        values: Value maps (else :func:`oracle_values`).
        detail_index: Transform shown in detail (else the one holding the selected action).
        reach_m: Arm reach replacing that of every arm of the observation, metres (None: the
            observation's own).

    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if reach_m is not None:
        arms = tuple(dataclasses.replace(arm, reach_m=reach_m) for arm in observation.arms)
        observation = dataclasses.replace(observation, arms=arms)
    masks = masks or observation_masks(transforms, observation)
    values = values or oracle_values(transforms, observation)
    pixels = {}
    if observation.state is not None:
        pixels = {
            n: world_to_pixel(observation.camera, p) for n, p in observation.state.keypoints.items()
        }
    action = select_action(
        transforms, observation, values, masks=masks, shoulders_px=shoulder_keypoints(pixels)
    )
    assert action.choice is not None  # select_action always records its choice
    k = action.choice.transform_index if detail_index is None else detail_index
    seen = transform_observation(transforms, observation)
    kind = action.kind
    panels = [
        ("observation + action", observation.rgb, None),
        (
            f"transform {k}: rot {np.degrees(transforms.transforms[k].rotation_rad):.1f} deg, "
            f"scale {transforms.transforms[k].scale}",
            seen.rgb[k],
            None,
        ),
        ("garment mask p&p", masks.garment_pick_place[k], "gray"),
        ("garment mask fling", masks.garment_fling[k], "gray"),
        ("workspace p&p", masks.workspace_pick_place[k], "gray"),
        ("workspace fling", masks.workspace_fling[k], "gray"),
        (
            "M_t fling (green) / p&p (blue)",
            _tint(seen.rgb[k], masks.fling[k], masks.pick_place[k]),
            None,
        ),
        (
            f"masked {kind.value} value (oracle)",
            np.where(masks.for_kind(kind)[k], values[kind][k], np.nan),
            "viridis",
        ),
    ]
    n_rot, n_scale = len(transforms.rotations_rad), len(transforms.scales)
    height, width = transforms.image_size
    mosaic = np.zeros((n_scale * height, n_rot * width, 3), np.uint8)
    for r in range(n_rot):
        for s in range(n_scale):
            i = transforms.index(r, s)
            tile = _tint(seen.rgb[i], masks.fling[i], masks.pick_place[i])
            mosaic[s * height : (s + 1) * height, r * width : (r + 1) * width] = tile
    fig = plt.figure(figsize=(16, 9.5), dpi=100)
    grid = fig.add_gridspec(3, 4, height_ratios=[1, 1, 1.25])
    for i, (title, image, cmap) in enumerate(panels):
        axis = fig.add_subplot(grid[i // 4, i % 4])
        axis.imshow(image, cmap=cmap, interpolation="nearest")
        axis.set_title(title, fontsize=9)
        axis.set_axis_off()
        if i == 0:
            _draw_action(axis, action)
            for point in pixels.values():
                axis.plot(point[1], point[0], "w.", markersize=4)
        if i == 7:
            col = action.info["transformed_pixel"][2]
            row = action.info["transformed_pixel"][1]
            axis.plot(col, row, "r+", markersize=12)
    axis = fig.add_subplot(grid[2, :])
    axis.imshow(mosaic, interpolation="nearest")
    axis.set_title(
        f"transform set '{transforms.name}': {n_rot} rotations (columns) x scales {transforms.scales} (rows); "
        "green = valid fling, blue = valid p&p",
        fontsize=9,
    )
    axis.set_axis_off()
    fig.tight_layout()
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    plt.close(fig)
    return action


def _draw_action(axis: object, action: PrimitiveAction) -> None:
    picks = np.asarray(action.picks_pixel)
    if action.kind is PrimitiveKind.FLING:
        axis.plot(picks[:, 1], picks[:, 0], "g-o", markersize=5)  # type: ignore[attr-defined]
    else:
        place = np.asarray(action.places_pixel)
        axis.annotate(  # type: ignore[attr-defined]
            "",
            xy=(place[0, 1], place[0, 0]),
            xytext=(picks[0, 1], picks[0, 0]),
            arrowprops={"arrowstyle": "->", "color": "red"},
        )
