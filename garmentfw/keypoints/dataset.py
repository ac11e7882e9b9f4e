"""A keypoint dataset from recorded runs: flattened observations labelled with their keypoints.

``garmentfw keypoints dataset RUNS... OUT`` reads every step of the recorded runs (MCAP) and
keeps each observation whose coverage exceeds ``min_coverage`` (the paper: 0.8): every step's
``after`` (coverage: the step's ``coverage`` metric) and each episode's initial observation
(coverage of its mask against its target's flat area), with the privileged keypoints of its
category (the
template's names: long sleeve 6, pants and skirt 4), named by side
(:func:`garmentfw.keypoints.name_by_side`) and projected to pixels as labels. One file per
category, ``OUT/<category>.npz``, loadable with NumPy alone:

- ``rgb`` (N, H, W, 3) uint8 and ``mask`` (N, H, W) bool: the observation and its garment mask;
- ``keypoints_px`` (N, K, 2) float32: (row, col) of each keypoint, in ``names`` order;
- ``names`` (K,) str; ``episode_ids`` (N,) str and ``step_index`` (N,) int: where each came from,
  the step it followed (-1: the initial observation; split by episode for a held-out set);
  ``coverage`` (N,) float32.

``OUT/meta.json`` lists the sources, the threshold and the counts. Files are written whole
(to a temporary name, then renamed).
"""

from __future__ import annotations

import json
import os
import zipfile
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.keypoints.sides import name_by_side
from garmentfw.types import GarmentCategory, Observation
from garmentfw.validation import check_output_dir

__all__ = ["KeypointDataset", "build_keypoint_dataset", "keypoint_names", "load_keypoint_dataset"]


def keypoint_names(category: GarmentCategory | str) -> tuple[str, ...]:
    """The category's keypoints in label order (its garment template's names, a plugin's too)."""
    from garmentfw.garments import template

    return template(category).keypoint_names


@dataclass(frozen=True, eq=False)
class KeypointDataset:
    """One category's labelled images (the arrays of ``<category>.npz``)."""

    category: GarmentCategory
    rgb: np.ndarray
    """(N, H, W, 3) uint8 observations."""
    mask: np.ndarray
    """(N, H, W) bool garment masks."""
    keypoints_px: np.ndarray
    """(N, K, 2) float32 (row, col) labels, pixels."""
    names: tuple[str, ...]
    """The K keypoint names, in label order."""
    episode_ids: np.ndarray
    """(N,) str: the episode of each image."""
    step_index: np.ndarray
    """(N,) int: its step in the episode."""
    coverage: np.ndarray
    """(N,) float32: its coverage."""

    def __len__(self) -> int:
        return len(self.rgb)


def _labels(observation: Observation, names: tuple[str, ...]) -> np.ndarray | None:
    state = observation.state
    if state is None or any(n not in state.keypoints for n in names):
        return None
    world = name_by_side({n: np.asarray(state.keypoints[n], np.float64) for n in names})
    points = np.stack([world[n] for n in names])
    return world_to_pixel(observation.camera, points).astype(np.float32)


def _write_npz(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    partial = path.with_name(path.name + ".partial.npz")
    np.savez_compressed(partial, allow_pickle=False, **arrays)
    os.replace(partial, path)


def build_keypoint_dataset(sources: Iterable[str | Path], out: str | Path, *,
                           min_coverage: float = 0.8) -> dict[str, int]:
    """Write ``OUT/<category>.npz`` and ``OUT/meta.json``; returns images per category.

    Raises:
        ConfigError: A source is not a recording, OUT cannot be written, or no observation
            passes the threshold.

    """
    from garmentfw.metrics import observation_coverage
    from garmentfw.record import iter_episodes

    out = Path(out)
    check_output_dir(out, what="the dataset folder", hint="give another OUT")
    names_given = [str(s) for s in sources]
    rows: dict[str, list[tuple[Observation, np.ndarray, str, int, float]]] = {}
    episodes = 0
    try:
        for episode in iter_episodes(names_given, allow_incomplete=True, frames=False):
            episodes += 1
            category = str(episode.meta.task.garment.category)
            names = keypoint_names(category)
            seen = [(step.after, step.index, float(step.metrics.get("coverage", float("nan"))))
                    for step in episode.steps]
            if episode.steps:
                initial = episode.steps[0].before
                covered = observation_coverage(initial)
                seen.insert(0, (initial, -1, float("nan") if covered is None else covered))
            for observation, index, coverage in seen:
                labels = _labels(observation, names) if coverage > min_coverage else None
                if labels is not None:
                    rows.setdefault(category, []).append(
                        (observation, labels, episode.meta.episode_id, index, coverage))
    except GarmentfwError as error:
        raise ConfigError(f"keypoints dataset: {error}; give MCAP run directories") from None
    if not rows:
        raise ConfigError(f"keypoints dataset: no observation of the {episodes} episodes in "
                          f"{', '.join(names_given)} has coverage above {min_coverage} and "
                          "privileged keypoints; record runs that flatten garments")
    out.mkdir(parents=True, exist_ok=True)
    counts = {}
    for category, items in sorted(rows.items()):
        _write_npz(out / f"{category}.npz", {
            "rgb": np.stack([np.asarray(o.rgb, np.uint8) for o, *_ in items]),
            "mask": np.stack([np.asarray(o.mask, bool) for o, *_ in items]),
            "keypoints_px": np.stack([labels for _, labels, *_ in items]),
            "names": np.array(keypoint_names(category)),
            "episode_ids": np.array([e for _, _, e, _, _ in items]),
            "step_index": np.array([i for *_, i, _ in items], np.int32),
            "coverage": np.array([c for *_, c in items], np.float32),
        })
        counts[category] = len(items)
    meta = {"sources": names_given, "min_coverage": min_coverage, "episodes": episodes,
            "images": counts}
    (out / "meta.json").write_text(json.dumps(meta, indent=1) + "\n")
    return counts


def load_keypoint_dataset(path: str | Path) -> KeypointDataset:
    """Read one ``<category>.npz`` written by :func:`build_keypoint_dataset`.

    Raises:
        ConfigError: The file is missing, truncated or not such a dataset.

    """
    path = Path(path)
    try:
        with np.load(path) as data:
            arrays = {k: data[k] for k in ("rgb", "mask", "keypoints_px", "names", "episode_ids",
                                           "step_index", "coverage")}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as error:
        raise ConfigError(f"{path}: not a keypoint dataset ({error}); build one with "
                          "garmentfw keypoints dataset RUNS... OUT") from None
    return KeypointDataset(category=GarmentCategory(path.stem), rgb=arrays["rgb"],
                           mask=arrays["mask"], keypoints_px=arrays["keypoints_px"],
                           names=tuple(str(n) for n in arrays["names"]),
                           episode_ids=arrays["episode_ids"], step_index=arrays["step_index"],
                           coverage=arrays["coverage"])
