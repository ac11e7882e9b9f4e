"""The paper's folding heuristics (its Appendix D) as fold steps from world keypoints.

- **Long sleeve** (keypoints ``left_sleeve``, ``right_sleeve``, ``left_shoulder``,
  ``right_shoulder``, ``left_bottom``, ``right_bottom``): both sleeves in at once, each end
  onto the body just inside its side line; then in half, bottom to top, both bottom corners
  onto the shoulders.
- **Pants and skirt** (``left_waist``, ``right_waist``, ``left_bottom``, ``right_bottom``):
  along the waist-bottom line, the left half onto the right; then the waist, both layers,
  three quarters of the way down to the bottom.

Every step is one ``fold_step`` with two grasps, one arm each; the arms are assigned so that
the farther of the two carries is as short as possible (:func:`assign_arms`), and the step's
``info["reach_needed_m"]`` says how far that is. ``left`` and ``right`` are the
garment's own sides (the template's names); the plan does not depend on how the garment lies
on the table.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.errors import ConfigError, MissingKeypointsError
from garmentfw.folding.config import HeuristicFolderConfig
from garmentfw.types import ArmBase, GarmentCategory, Observation, PrimitiveAction, PrimitiveKind

__all__ = ["PLANS", "HeuristicFolder", "assign_arms", "fold_long_sleeve", "fold_lower_body", "require_keypoints"]

Keypoints = Mapping[str, np.ndarray]
Move = tuple[np.ndarray, np.ndarray, str]  # (2, 3) picks, (2, 3) places, step name


def require_keypoints(keypoints: Keypoints, names: Sequence[str], category: GarmentCategory
                      ) -> list[np.ndarray]:
    """The (3,) world points of ``names``, in order, for a folder's plan.

    Raises:
        MissingKeypointsError: One of ``names`` is not in ``keypoints``.

    """
    missing = [n for n in names if n not in keypoints]
    if missing:
        raise MissingKeypointsError(f"folding a {category.value} needs the keypoints {list(names)}; "
                                    f"missing {missing} (give all of them, detected or privileged)")
    return [np.asarray(keypoints[n], np.float64).reshape(3) for n in names]


def fold_long_sleeve(keypoints: Keypoints, config: HeuristicFolderConfig) -> list[Move]:
    """The two long-sleeve folds: sleeves in, then bottom to top (world metres)."""
    names = ("left_sleeve", "right_sleeve", "left_shoulder", "right_shoulder", "left_bottom",
             "right_bottom")
    ls, rs, lsh, rsh, lb, rb = require_keypoints(keypoints, names, GarmentCategory.LONG_SLEEVE)
    across = rsh - lsh  # left to right, the shoulder width
    left_in = lsh + config.sleeve_drop * (lb - lsh) + config.sleeve_inset * across
    right_in = rsh + config.sleeve_drop * (rb - rsh) - config.sleeve_inset * across
    up_l, up_r = lsh - lb, rsh - rb
    top_l = lsh + config.half_fold_overshoot * up_l
    top_r = rsh + config.half_fold_overshoot * up_r
    return [(np.stack([ls, rs]), np.stack([left_in, right_in]), "sleeves_in"),
            (np.stack([lb, rb]), np.stack([top_l, top_r]), "bottom_to_top")]


def fold_lower_body(keypoints: Keypoints, config: HeuristicFolderConfig,
                    category: GarmentCategory = GarmentCategory.PANTS) -> list[Move]:
    """The two pants / skirt folds: left half onto the right, then the waist down (world metres)."""
    lw, rw, lb, rb = require_keypoints(keypoints, ("left_waist", "right_waist", "left_bottom",
                                                   "right_bottom"), category)
    middle_waist = 0.5 * (lw + rw)
    down = 0.5 * (lb + rb) - middle_waist  # waist to bottom, along the garment
    f = config.lower_fold_fraction
    return [(np.stack([lw, lb]), np.stack([rw, rb]), "left_onto_right"),
            (np.stack([middle_waist, rw]), np.stack([middle_waist + f * down, rw + f * down]),
             "waist_down")]


PLANS: Mapping[GarmentCategory, Callable[[Keypoints, HeuristicFolderConfig], list[Move]]] = {
    GarmentCategory.LONG_SLEEVE: fold_long_sleeve,
    GarmentCategory.PANTS: lambda k, c: fold_lower_body(k, c, GarmentCategory.PANTS),
    GarmentCategory.SKIRT: lambda k, c: fold_lower_body(k, c, GarmentCategory.SKIRT),
}
"""Category -> its fold plan."""


def assign_arms(picks: np.ndarray, places: np.ndarray, arms: Sequence[ArmBase]
                ) -> tuple[tuple[str, str], float]:
    """The arms of a two-grasp fold step and the reach it needs of them.

    Returns:
        ((arm of grasp 0, arm of grasp 1), the longest table-plane distance in metres from an
        arm's base to its pick or place), the order whose longest distance is the shorter.

    """
    if len(arms) < 2:
        raise ConfigError(f"a two-grasp fold needs two arms; the observation reports {len(arms)}")
    a, b = arms[0], arms[1]

    def longest(first: ArmBase, second: ArmBase) -> float:
        return max(first.distance_xy_m(picks[0]), first.distance_xy_m(places[0]),
                   second.distance_xy_m(picks[1]), second.distance_xy_m(places[1]))

    straight, crossed = longest(a, b), longest(b, a)
    return ((a.name, b.name), straight) if straight <= crossed else ((b.name, a.name), crossed)


class HeuristicFolder:
    """The paper's heuristics for long sleeves, pants and skirts (:class:`garmentfw.core.Folder`)."""

    def __init__(self, config: HeuristicFolderConfig | None = None) -> None:
        self.config = config or HeuristicFolderConfig()

    def plan(self, observation: Observation, keypoints_world: Mapping[str, np.ndarray],
             category: GarmentCategory) -> Sequence[PrimitiveAction]:
        """The fold steps (``fold_step``, two grasps each) of ``category``, in order.

        Raises:
            ConfigError: The category has no heuristic.
            MissingKeypointsError: A keypoint it needs is missing.

        """
        if category not in PLANS:
            raise ConfigError(f"no folding heuristic for {category.value}; the heuristic folder "
                              f"folds {', '.join(c.value for c in PLANS)}")
        camera, steps = observation.camera, []
        for picks, places, name in PLANS[category](keypoints_world, self.config):
            arms, reach = assign_arms(picks, places, observation.arms)
            steps.append(PrimitiveAction(
                kind=PrimitiveKind.FOLD_STEP, picks_world=picks, places_world=places,
                picks_pixel=world_to_pixel(camera, picks), places_pixel=world_to_pixel(camera, places),
                arms=arms, info={"folder": "heuristic", "step": name, "category": category.value,
                                 "reach_needed_m": round(reach, 4)}))
        return steps
