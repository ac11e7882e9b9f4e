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

Closed loop (:meth:`HeuristicFolder.plan_step`): each step from the keypoints found just before
it. The long sleeve's second fold reads the bottom corners and shoulders again (the sleeves
moved); the pants' and skirt's reads the right waist again and keeps the fold line of the first
(the middle of the waist and of the bottom: where the first fold's grasps crossed).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from garmentfw.camera import world_to_pixel
from garmentfw.errors import ConfigError, MissingKeypointsError
from garmentfw.folding.config import HeuristicFolderConfig
from garmentfw.types import ArmBase, GarmentCategory, Observation, PrimitiveAction, PrimitiveKind

__all__ = ["PLANS", "STEP_KEYPOINTS", "HeuristicFolder", "assign_arms", "fold_long_sleeve", "fold_lower_body",
           "require_keypoints"]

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


_SHIRT = ("left_sleeve", "right_sleeve", "left_shoulder", "right_shoulder", "left_bottom", "right_bottom")
_HALF = ("left_shoulder", "right_shoulder", "left_bottom", "right_bottom")
_LOWER = ("left_waist", "right_waist", "left_bottom", "right_bottom")
STEP_KEYPOINTS: Mapping[GarmentCategory, tuple[tuple[str, ...], ...]] = {
    GarmentCategory.LONG_SLEEVE: (_HALF, _HALF),
    GarmentCategory.PANTS: (_LOWER, ("right_waist", "right_bottom")),
    GarmentCategory.SKIRT: (_LOWER, ("right_waist", "right_bottom")),
}
"""Category -> per step of its closed-loop plan, the keypoints whose layout is checked before
it (:func:`garmentfw.folding.checks.implausible`): the garment's frame, which the earlier steps
left in place (a shirt's shoulders and bottom corners; the right side of folded pants). The
sleeves are read but not checked: where they lie on an unfolded shirt varies."""


def _bottom_to_top(keypoints: Keypoints, config: HeuristicFolderConfig) -> Move:
    lsh, rsh, lb, rb = require_keypoints(keypoints, _HALF, GarmentCategory.LONG_SLEEVE)
    top_l = lsh + config.half_fold_overshoot * (lsh - lb)
    top_r = rsh + config.half_fold_overshoot * (rsh - rb)
    return np.stack([lb, rb]), np.stack([top_l, top_r]), "bottom_to_top"


def fold_long_sleeve(keypoints: Keypoints, config: HeuristicFolderConfig) -> list[Move]:
    """The two long-sleeve folds: sleeves in, then bottom to top (world metres)."""
    ls, rs, lsh, rsh, lb, rb = require_keypoints(keypoints, _SHIRT, GarmentCategory.LONG_SLEEVE)
    across = rsh - lsh  # left to right, the shoulder width
    left_in = lsh + config.sleeve_drop * (lb - lsh) + config.sleeve_inset * across
    right_in = rsh + config.sleeve_drop * (rb - rsh) - config.sleeve_inset * across
    return [(np.stack([ls, rs]), np.stack([left_in, right_in]), "sleeves_in"),
            _bottom_to_top(keypoints, config)]


def _waist_down(middle_waist: np.ndarray, right_waist: np.ndarray, down: np.ndarray,
                config: HeuristicFolderConfig) -> Move:
    f = config.lower_fold_fraction
    return (np.stack([middle_waist, right_waist]),
            np.stack([middle_waist + f * down, right_waist + f * down]), "waist_down")


def fold_lower_body(keypoints: Keypoints, config: HeuristicFolderConfig,
                    category: GarmentCategory = GarmentCategory.PANTS) -> list[Move]:
    """The two pants / skirt folds: left half onto the right, then the waist down (world metres)."""
    lw, rw, lb, rb = require_keypoints(keypoints, _LOWER, category)
    middle_waist = 0.5 * (lw + rw)
    down = 0.5 * (lb + rb) - middle_waist  # waist to bottom, along the garment
    return [(np.stack([lw, lb]), np.stack([rw, rb]), "left_onto_right"),
            _waist_down(middle_waist, rw, down, config)]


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
        _check_category(category)
        return [_action(observation, move, category) for move in PLANS[category](keypoints_world, self.config)]

    def plan_step(self, observation: Observation, keypoints_world: Mapping[str, np.ndarray],
                  category: GarmentCategory, done: Sequence[PrimitiveAction]) -> PrimitiveAction | None:
        """Step ``len(done)`` of the plan from the keypoints found after ``done`` (world metres).

        Raises:
            ConfigError: The category has no heuristic.
            MissingKeypointsError: A keypoint it needs is missing.

        """
        _check_category(category)
        if len(done) >= len(STEP_KEYPOINTS[category]):
            return None
        if not done:
            return _action(observation, PLANS[category](keypoints_world, self.config)[0], category)
        if category is GarmentCategory.LONG_SLEEVE:
            return _action(observation, _bottom_to_top(keypoints_world, self.config), category)
        first = done[0]  # left onto right: its grasps crossed the fold line at mid-waist and mid-bottom
        middle_waist = 0.5 * (first.picks_world[0] + np.asarray(first.places_world)[0])
        middle_bottom = 0.5 * (first.picks_world[1] + np.asarray(first.places_world)[1])
        (right_waist,) = require_keypoints(keypoints_world, ("right_waist",), category)
        return _action(observation, _waist_down(middle_waist, right_waist, middle_bottom - middle_waist,
                                                self.config), category)

    def step_keypoints(self, category: GarmentCategory, index: int) -> tuple[str, ...]:
        """The keypoints checked before step ``index`` of :meth:`plan_step` (:data:`STEP_KEYPOINTS`)."""
        _check_category(category)
        steps = STEP_KEYPOINTS[category]
        return steps[index] if index < len(steps) else ()


def _check_category(category: GarmentCategory) -> None:
    if category not in PLANS:
        raise ConfigError(f"no folding heuristic for {category.value}; the heuristic folder "
                          f"folds {', '.join(c.value for c in PLANS)}")


def _action(observation: Observation, move: Move, category: GarmentCategory) -> PrimitiveAction:
    picks, places, name = move
    arms, reach = assign_arms(picks, places, observation.arms)
    camera = observation.camera
    return PrimitiveAction(
        kind=PrimitiveKind.FOLD_STEP, picks_world=picks, places_world=places,
        picks_pixel=world_to_pixel(camera, picks), places_pixel=world_to_pixel(camera, places),
        arms=arms, info={"folder": "heuristic", "step": name, "category": category.value,
                         "reach_needed_m": round(reach, 4)})
