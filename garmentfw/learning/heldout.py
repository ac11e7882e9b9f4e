"""Learnability checks: does each head predict transitions it never trained on better than a mean.

A share of the transitions (``train.holdout_share``) goes to a held-out buffer instead of the
replay buffer; :func:`is_held_out` picks them by a hash of (seed, episode, step), so the split
does not depend on the worker count or on a resume. Every ``train.holdout_every_updates``
updates :func:`check_heads` compares, per head of a :class:`~.learner.CheckedLearner`, the
mean squared error of its predictions on the newest held-out transitions with that of the
*mean predictor* (the mean of the head's targets over the replay buffer, what a head that
learned nothing about the image would say):

- ``holdout_mse_<head>``: the head's held-out MSE (the target's unit squared);
- ``holdout_mean_mse_<head>``: the mean predictor's;
- ``holdout_ratio_<head>``: their ratio (below 1: the head learned something the image shows;
  0.8 or less: at least 20 % better than the mean); left out for a head whose held-out
  targets all equal the training mean (a reward term that is off), which is never flagged.

- ``holdout_slope_<head>``: the least-squares slope of the held-out targets on the head's
  predictions.

:func:`head_scales` turns a check into each map's factor at decision time, by one of the
:class:`Calibration` rules.

A head whose ratio is :data:`UNLEARNED_RATIO` or more after ``train.holdout_warmup_updates``
is reported once (:func:`unlearned_heads`).
"""

from __future__ import annotations

import enum
import hashlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from garmentfw.learning.buffer import ReplayBuffer
from garmentfw.learning.learner import CheckedLearner
from garmentfw.learning.transitions import TERM_PREFIX
from garmentfw.types import ByValue

__all__ = ["HOLDOUT_PREFIX", "MIN_CALIBRATION", "UNLEARNED_RATIO", "VALUE", "Calibration", "HeadCheck",
           "check_heads", "checks_of_values", "factors_by_rule", "head_scales", "head_values", "is_held_out", "log_row", "rule_factors",
           "saved_factors", "unlearned_heads", "warning_text"]


class Calibration(enum.StrEnum, metaclass=ByValue):
    """How a value-map policy weights each map by its head's held-out check at decision time."""

    OFF = "off"
    """The configured weights alone (the papers)."""
    SLOPE = "slope"
    """Factor ``slope - 2 slope_se``: the lower bound of the least-squares slope of the held-out
    targets on the predictions (what the held-out transitions vouch for a difference between two
    predictions to be worth)."""
    EXPLAINED = "explained"
    """Factor ``1 - ratio``: the share of the held-out targets' variance about the training mean
    that the head explains; a head no better than the mean gets no say."""

UNLEARNED_RATIO = 0.95
"""A head whose held-out MSE is this share of the mean predictor's or more learned nothing the
held-out images show (less than 5 % better than the mean: within the noise of a few hundred
held-out transitions)."""
HOLDOUT_PREFIX = "holdout_"
"""Prefix of the held-out check's keys in ``train_log.jsonl`` and TensorBoard."""

_BATCH = 32  # held-out transitions per forward pass
MIN_CALIBRATION = 32
"""Held-out transitions needed before the maps are weighted by their slopes (:func:`head_scales`)."""
VALUE = "value"
"""Name of the weighted sum of the heads in a multi-head learner's checks."""


def is_held_out(seed: int, episode_id: str, step_index: int, share: float) -> bool:
    """Whether transition ``step_index`` of ``episode_id`` is held out in a run of ``seed``.

    A uniform draw from the BLAKE2 hash of the three, below ``share`` in [0, 1].
    """
    if share <= 0.0:
        return False
    digest = hashlib.blake2b(f"{seed}/{episode_id}/{step_index}".encode(), digest_size=8).digest()
    return int.from_bytes(digest, "little") / 2.0**64 < share


@dataclass(frozen=True)
class HeadCheck:
    """One head's held-out errors."""

    head: str
    """Head name (an encoder of the learner)."""
    mse: float
    """Mean squared error of the head on the held-out transitions (target unit squared)."""
    mean_mse: float
    """Mean squared error of the training targets' mean on the same transitions."""
    count: int
    """Held-out transitions evaluated."""
    slope: float = 1.0
    """Least-squares slope of the held-out targets on the head's predictions (dimensionless):
    how much of a difference between two predictions is a difference of the targets. About 1
    for a head that predicts its target, 0 for one whose predictions are noise (0 too when its
    predictions do not vary)."""
    slope_se: float = 0.0
    """Standard error of :attr:`slope` (large when the predictions hardly vary)."""

    @property
    def constant(self) -> bool:
        """The held-out targets all equal the training mean: nothing to learn, so no ratio.

        E.g. a reward term that is off (always 0).
        """
        return self.mean_mse == 0.0

    @property
    def ratio(self) -> float:
        """``mse / mean_mse`` (NaN for a :attr:`constant` target)."""
        return self.mse / self.mean_mse if not self.constant else float("nan")


def check_heads(learner: CheckedLearner, holdout: ReplayBuffer, train: ReplayBuffer,
                size: int) -> tuple[HeadCheck, ...]:
    """Each head on the newest ``size`` held-out transitions against the training mean.

    Returns nothing when either buffer is empty.
    """
    if not len(holdout) or not len(train):
        return ()
    return checks_of_values(*head_values(learner, holdout, train, size))


def checks_of_values(means: Mapping[str, float], predicted: Mapping[str, np.ndarray],
                     targets: Mapping[str, np.ndarray]) -> tuple[HeadCheck, ...]:
    """Each head's :class:`HeadCheck` from :func:`head_values`' (means, predictions, targets)."""
    count = len(next(iter(targets.values()))) if targets else 0
    checks = []
    for head, guess in predicted.items():
        truth = targets[head]
        slope, error = _slope(guess, truth)
        checks.append(HeadCheck(head=head, mse=float(np.mean((guess - truth) ** 2)),
                                mean_mse=float(np.mean((means[head] - truth) ** 2)), count=count,
                                slope=slope, slope_se=error))
    return tuple(checks)


def head_values(learner: CheckedLearner, holdout: ReplayBuffer, train: ReplayBuffer, size: int
                ) -> tuple[dict[str, float], dict[str, np.ndarray], dict[str, np.ndarray]]:
    """(training mean, predictions, targets) of each head on the newest ``size`` held-out transitions.

    The mean is that of the head's targets over ``train``; predictions and targets are (n,)
    arrays in the held-out buffer's order (the reward terms' units).
    """
    terms = [name for name in (train.schema.columns() if train.schema else {})
             if name.startswith(TERM_PREFIX)]
    means = {head: float(np.mean(values))
             for head, values in learner.head_targets(train.columns(terms)).items()}
    batch = holdout.newest(size)
    count = len(batch["kind"])
    predicted: dict[str, list[np.ndarray]] = {}
    targets: dict[str, list[np.ndarray]] = {}
    for start in range(0, count, _BATCH):
        part = {name: column[start:start + _BATCH] for name, column in batch.items()}
        for head, values in learner.head_predictions(part).items():
            predicted.setdefault(head, []).append(np.asarray(values, np.float64))
        for head, values in learner.head_targets(part).items():
            targets.setdefault(head, []).append(np.asarray(values, np.float64))
    return (means, {h: np.concatenate(v) for h, v in predicted.items()},
            {h: np.concatenate(v) for h, v in targets.items()})


def _slope(guess: np.ndarray, truth: np.ndarray) -> tuple[float, float]:
    """Least-squares slope of ``truth`` on ``guess`` and its standard error.

    (0, inf) when ``guess`` does not vary or there are fewer than 3 points.
    """
    centred = guess - guess.mean()
    spread = float(np.sum(centred**2))
    if len(guess) < 3 or spread <= 1e-18:
        return 0.0, float("inf")
    slope = float(np.sum(centred * (truth - truth.mean())) / spread)
    residual = truth - truth.mean() - slope * centred
    return slope, float(np.sqrt(np.sum(residual**2) / (len(guess) - 2) / spread))


def head_scales(checks: tuple[HeadCheck, ...], rule: Calibration = Calibration.SLOPE, *,
                minimum_count: int = MIN_CALIBRATION) -> dict[str, float]:
    """Head name -> the factor its map gets at decision time under ``rule``, in [0, 1].

    The best linear estimate of a head's target from its prediction ``p`` is ``a + slope p``;
    within one decision ``a`` is the same for every action, so weighting each map by its slope
    ranks the actions by what the held-out transitions say the maps are worth.
    :attr:`Calibration.SLOPE` takes the slope's lower bound, ``slope - 2 slope_se``;
    :attr:`Calibration.EXPLAINED` the explained share ``1 - ratio`` (0 for a head no better than
    the mean, and for a constant target). Both clipped to [0, 1]: a head that predicts nothing
    gets no say, one that predicts well keeps its weight. Empty (every factor 1) under
    :attr:`Calibration.OFF` or until ``minimum_count`` transitions are held out. The weighted
    ``value`` is not a head of its own here.
    """
    rule = Calibration(rule)
    if rule is Calibration.OFF or not checks or checks[0].count < minimum_count:
        return {}
    return {c.head: min(1.0, max(0.0, _factor(c, rule))) for c in checks if c.head != VALUE}


def _factor(check: HeadCheck, rule: Calibration) -> float:
    if rule is Calibration.SLOPE:
        return check.slope - 2.0 * check.slope_se
    return 0.0 if check.constant else 1.0 - check.ratio


def factors_by_rule(checks: tuple[HeadCheck, ...], *,
                    minimum_count: int = MIN_CALIBRATION) -> dict[str, dict[str, float]]:
    """Rule value -> :func:`head_scales` under it, for every rule but :attr:`Calibration.OFF`.

    What a training run keeps in its checkpoints, so that a policy may decide by any rule later.
    """
    return {rule.value: head_scales(checks, rule, minimum_count=minimum_count)
            for rule in Calibration if rule is not Calibration.OFF}


def saved_factors(saved: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """A checkpoint's ``head_scales`` as rule -> head -> factor (:func:`factors_by_rule`).

    A checkpoint written before the rules existed holds the slope factors alone (head -> factor).
    """
    if saved and all(isinstance(v, (int, float)) for v in saved.values()):
        saved = {Calibration.SLOPE.value: saved}
    return {str(rule): {str(k): float(v) for k, v in dict(factors).items()}
            for rule, factors in saved.items()}


def rule_factors(saved: Mapping[str, Any], rule: Calibration) -> dict[str, float]:
    """The factors of ``rule`` in a checkpoint's (or a job's) ``head_scales``; {} under ``off``."""
    rule = Calibration(rule)
    return {} if rule is Calibration.OFF else saved_factors(saved).get(rule.value, {})


def log_row(checks: tuple[HeadCheck, ...]) -> dict[str, float]:
    """The ``holdout_*`` keys of a training log row."""
    row: dict[str, float] = {}
    for check in checks:
        row[f"{HOLDOUT_PREFIX}mse_{check.head}"] = check.mse
        row[f"{HOLDOUT_PREFIX}mean_mse_{check.head}"] = check.mean_mse
        row[f"{HOLDOUT_PREFIX}slope_{check.head}"] = check.slope
        if not check.constant:
            row[f"{HOLDOUT_PREFIX}ratio_{check.head}"] = check.ratio
    if checks:
        row[f"{HOLDOUT_PREFIX}count"] = float(checks[0].count)
    return row


def unlearned_heads(checks: tuple[HeadCheck, ...], *, ratio: float = UNLEARNED_RATIO) -> list[str]:
    """Names of the heads that do no better than the mean predictor (``ratio`` or above).

    A head with a :attr:`HeadCheck.constant` target is not one of them.
    """
    return [c.head for c in checks if not c.constant and not c.ratio < ratio]


def warning_text(check: HeadCheck, updates: int) -> str:
    """The one-line warning of a head that learned nothing the held-out transitions show."""
    return (f"warning: head '{check.head}' predicts held-out transitions no better than their mean "
            f"after {updates} updates (MSE {check.mse:.3g} vs {check.mean_mse:.3g} for the mean, "
            f"{check.count} transitions): its map is noise at decision time; check how much of its "
            "reward term the observation shows (python -m garmentfw.learning.visibility RUN_DIR)")

