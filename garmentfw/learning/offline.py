"""Offline data: the steps of recorded episodes as training transitions (``train.data``).

Any recorded run trains a spatial-action-map learner: its MCAP episodes are read back
(:mod:`garmentfw.record.reader`), or its LeRobot dataset (:mod:`.lerobot_data`), and every step
becomes a :class:`Transition`. A step chosen on
the learner's own transform set keeps its transformed pixel; any other action (a scripted
policy, another transform set, a demonstration) is encoded to the nearest action of the
learner's set (:func:`garmentfw.spatial.encode_action`) and kept when that lies within
``max_error_px`` of it.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.learning.transitions import NotATrainingStepError, Transition
from garmentfw.types import PrimitiveKind, StepRecord

if TYPE_CHECKING:
    from garmentfw.core import Reward
    from garmentfw.spatial import TransformSet

__all__ = ["OfflineData", "load_offline"]

_SPATIAL = (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)


@dataclass(frozen=True)
class OfflineData:
    """The transitions read from recorded runs, and what was left out."""

    transitions: tuple[Transition, ...]
    """Usable steps, in file and step order."""
    episodes: int
    """Episode files read."""
    encoded: int
    """Steps whose action was encoded onto the learner's transform set."""
    too_far: int
    """Steps left out: their nearest action of the set was more than ``max_error_px`` away."""
    not_spatial: int
    """Steps left out: a primitive that spatial action maps do not choose (e.g. a fold)."""
    other_primitive: int = 0
    """Steps left out: a primitive the learner's policy does not choose (p&p-only, fling-only)."""

    def summary(self) -> dict[str, int]:
        """The counts, for the training log."""
        return {"offline_episodes": self.episodes, "offline_transitions": len(self.transitions),
                "offline_encoded": self.encoded, "offline_too_far": self.too_far,
                "offline_not_spatial": self.not_spatial,
                "offline_other_primitive": self.other_primitive}


def _same_transform(step: StepRecord, transforms: TransformSet) -> bool:
    """The step's action was chosen on a set whose transform ``k`` equals ``transforms``' ``k``."""
    choice = step.action.choice
    raw = step.action.info.get("transformed_pixel")
    if choice is None or raw is None:
        return False
    k = int(raw[0])
    if k >= len(transforms) or step.before.rgb.shape[:2] != transforms.image_size:
        return False
    mine = transforms.transforms[k]
    return (math.isclose(mine.rotation_rad, choice.rotation_rad, abs_tol=1e-6)
            and math.isclose(mine.scale, choice.scale, rel_tol=1e-6))


def load_offline(sources: Iterable[str | Path], transforms: TransformSet | None, *,
                 max_error_px: float = 3.0,
                 kinds: Collection[PrimitiveKind] = _SPATIAL,
                 reward: Reward | None = None) -> OfflineData:
    """Every usable step of the recorded runs ``sources``, source by source.

    Args:
        sources: MCAP run directories (their ``episodes/``), folders of ``.mcap`` or files, and
            LeRobot datasets exported by ``garmentfw export lerobot`` (their root folders).
        transforms: The learner's :class:`garmentfw.spatial.TransformSet`; None keeps only
            MCAP steps that carry a transformed pixel (a LeRobot dataset then cannot be read).
        max_error_px: Largest distance, observation pixels, between an encoded action's points
            and the recorded ones.
        kinds: The primitives the learner's policy chooses; steps of others are left out.
        reward: Re-score each MCAP step with this reward (the training run's), from the
            recorded task and privileged states, so that recorded and new transitions share
            one reward; None keeps the recorded terms. LeRobot datasets keep theirs (they
            hold no privileged state).

    Raises:
        ConfigError: In one line: a source is missing or not a recording, or nothing in it
            can train (naming why).

    """
    from garmentfw.learning.lerobot_data import is_lerobot_dataset, lerobot_transitions

    names = [str(s) for s in sources]
    parts = [_only(lerobot_transitions(name, transforms, max_error_px=max_error_px), kinds)
             if is_lerobot_dataset(name) else _mcap(name, transforms, max_error_px, reward, kinds)
             for name in names]
    data = OfflineData(tuple(t for part in parts for t in part.transitions),
                       *(sum(getattr(part, key) for part in parts) for key in
                         ("episodes", "encoded", "too_far", "not_spatial", "other_primitive")))
    if not data.transitions:
        raise ConfigError(
            f"train.data ({', '.join(names)}): none of the {data.episodes} episodes has a step to "
            f"train on ({data.too_far} actions farther than {max_error_px} px from the transform "
            f"set, {data.not_spatial} not a fling or pick-and-place, {data.other_primitive} of a "
            f"primitive the policy does not choose)")
    return data


def _only(data: OfflineData, kinds: Collection[PrimitiveKind]) -> OfflineData:
    """``data`` without the transitions of primitives not in ``kinds``."""
    kept = tuple(t for t in data.transitions if t.kind in kinds)
    return replace(data, transitions=kept,
                   other_primitive=data.other_primitive + len(data.transitions) - len(kept))


def _mcap(source: str, transforms: TransformSet | None, max_error_px: float,
          reward: Reward | None, kinds: Collection[PrimitiveKind]) -> OfflineData:
    """The usable steps of one MCAP run directory, folder or file."""
    from garmentfw.record import iter_episodes
    from garmentfw.spatial import encode_action

    kept: list[Transition] = []
    episodes = encoded = too_far = not_spatial = other = 0
    try:
        for episode in iter_episodes(source, allow_incomplete=True, frames=False):
            episodes += 1
            for step in episode.steps:
                if step.action.kind not in _SPATIAL:
                    not_spatial += 1
                    continue
                if step.action.kind not in kinds:
                    other += 1
                    continue
                if reward is not None:
                    value, terms = reward(episode.meta.task, step.before, step.after)
                    step = replace(step, reward=float(value), reward_terms=dict(terms))
                if transforms is None or _same_transform(step, transforms):
                    kept.append(Transition.from_step(step))
                    continue
                code = encode_action(transforms, step.action, step.before.camera)
                if code.error_px > max_error_px:
                    too_far += 1
                    continue
                kept.append(Transition.from_step(
                    step, choice=(code.transform_index, *code.pixel)))
                encoded += 1
    except NotATrainingStepError as error:
        raise ConfigError(f"train.data: {error}") from None
    except GarmentfwError as error:
        raise ConfigError(f"train.data: {error}; give MCAP run directories (recorder=mcap) or "
                          "LeRobot datasets (garmentfw export lerobot)") from None
    return OfflineData(tuple(kept), episodes, encoded, too_far, not_spatial, other)
