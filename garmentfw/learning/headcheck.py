"""Each head of a saved training run on all of its held-out transitions, with intervals.

The check a training run logs (:func:`garmentfw.learning.heldout.check_heads`) reads the newest
``train.holdout_eval_size`` held-out transitions, so its ratio has the sampling error of a few
hundred transitions and follows the current policy. :func:`run_head_checks` reads a run's
latest full checkpoint (its learner, replay buffer and held-out buffer) and scores each head
on every held-out transition, with a bootstrap interval of the ratio to the mean predictor
(``garmentfw inspect RUN_DIR --heads``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from garmentfw.config import build
from garmentfw.config.checks import latest_checkpoint
from garmentfw.errors import ConfigError
from garmentfw.learning.heldout import HeadCheck, checks_of_values, head_values
from garmentfw.learning.learner import CheckedLearner, LearnerState
from garmentfw.learning.train import PUSHED
from garmentfw.metrics.stats import Interval, ratio_interval
from garmentfw.registry import ComponentKind

__all__ = ["RunHeadCheck", "head_table", "run_head_checks"]


@dataclass(frozen=True)
class RunHeadCheck:
    """One head's check on every held-out transition of a run."""

    check: HeadCheck
    """MSE, the mean's MSE, count and slope (:class:`~garmentfw.learning.heldout.HeadCheck`)."""
    ratio: Interval | None
    """The MSE ratio to the mean's with its bootstrap interval (dimensionless); None for a
    constant target."""


def run_head_checks(source: str | Path, *, resamples: int = 1000, level: float = 0.95,
                    seed: int = 0) -> tuple[Path, int, tuple[RunHeadCheck, ...]]:
    """(checkpoint folder, its environment steps, each head's check) of a run's latest checkpoint.

    ``source``: a training run directory or a checkpoint folder holding the buffers. The
    interval resamples the held-out transitions ``resamples`` times (percentile bootstrap).

    Raises:
        ConfigError: No checkpoint there, it holds no held-out transitions, or its policy
            has no learner with a held-out check.

    """
    from garmentfw.learning.checkpoint import load_checkpoint

    try:
        path = latest_checkpoint(source)
    except ConfigError:
        raise ConfigError(f"{source} is neither a checkpoint folder nor a training run directory "
                          "with checkpoints/latest: give the run directory of a `garmentfw train`") from None
    saved = load_checkpoint(path)
    if saved.buffer is None or saved.holdout is None or not len(saved.holdout) or not len(saved.buffer):
        raise ConfigError(f"{path}: the checkpoint holds no replay or held-out transitions (only a "
                          "training run's checkpoints/latest does)")
    run = dict(saved.config.get("run") or {})
    policy = dict(run.get("policy") or {})
    name = str((run.get("train") or {}).get("learner") or policy.get("name", ""))
    learner = build(ComponentKind.LEARNER, {**policy, "name": name})
    if not isinstance(learner, CheckedLearner):
        raise ConfigError(f"{path}: the learner of policy '{name}' has no held-out check")
    learner.load_state(LearnerState(
        weights={k: v for k, v in saved.learner.weights.items() if not k.startswith(PUSHED)},
        optimizer=saved.learner.optimizer))
    means, predicted, targets = head_values(learner, saved.holdout, saved.buffer, len(saved.holdout))
    checks = checks_of_values(means, predicted, targets)
    results = []
    for check in checks:
        truth = targets[check.head]
        results.append(RunHeadCheck(check, None if check.constant else ratio_interval(
            (predicted[check.head] - truth) ** 2, (means[check.head] - truth) ** 2,
            seed=seed, level=level, resamples=resamples)))
    progress = dict(saved.config.get("progress") or {})
    return path, int(progress.get("env_steps", saved.step)), tuple(results)


def head_table(checks: tuple[RunHeadCheck, ...]) -> str:
    """A Markdown table of :func:`run_head_checks`' result."""
    lines = ["| head | held out | MSE | the mean's MSE | ratio [interval] | slope |",
             "|---|---|---|---|---|---|"]
    for c in checks:
        ratio = (f"{c.ratio.mean:.2f} [{c.ratio.low:.2f}, {c.ratio.high:.2f}]"
                 if c.ratio is not None else "- (constant target)")
        lines.append(f"| {c.check.head} | {c.check.count} | {c.check.mse:.5f} | {c.check.mean_mse:.5f} "
                     f"| {ratio} | {c.check.slope:.2f} |")
    return "\n".join(lines)
