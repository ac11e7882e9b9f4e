"""Summary statistics over episodes: the mean with a seeded bootstrap confidence interval."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["Interval", "mean_interval", "proportion_interval", "ratio_interval"]


@dataclass(frozen=True)
class Interval:
    """The mean of ``n`` values, their (population) standard deviation and an interval."""

    mean: float
    std: float
    low: float
    """Lower bound of the interval of the mean (same unit as the values)."""
    high: float
    """Upper bound of the interval of the mean."""
    n: int
    level: float
    """Confidence level of [low, high], e.g. 0.95."""

    def as_dict(self) -> dict[str, float | int]:
        """The fields as a JSON-ready mapping."""
        return asdict(self)


def mean_interval(values: Sequence[float], *, seed: int = 0, level: float = 0.95,
                  resamples: int = 10_000) -> Interval:
    """The mean of ``values`` with its percentile-bootstrap interval.

    ``resamples`` resamplings of the values with replacement, drawn from
    ``numpy.random.default_rng(seed)``: the same values and seed give the same interval. With
    one value the interval is that value.
    """
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0:
        raise ValueError("mean_interval needs at least one value")
    mean, std = float(v.mean()), float(v.std())
    if v.size == 1:
        return Interval(mean, 0.0, mean, mean, 1, level)
    rng = np.random.default_rng(seed)
    means = v[rng.integers(0, v.size, size=(resamples, v.size))].mean(axis=1)
    tail = 0.5 * (1.0 - level)
    low, high = np.quantile(means, [tail, 1.0 - tail])
    return Interval(mean, std, float(low), float(high), int(v.size), level)


def ratio_interval(numerator: Sequence[float], denominator: Sequence[float], *, seed: int = 0,
                   level: float = 0.95, resamples: int = 10_000) -> Interval:
    """``mean(numerator) / mean(denominator)`` of paired values, with its percentile-bootstrap interval.

    The pairs are resampled together (e.g. a predictor's squared errors over a baseline's on
    the same samples); ``std`` is the deviation of the resampled ratios. Resamples whose
    denominator is 0 are left out; NaN bounds when every one is.

    Raises:
        ValueError: The sequences are empty or differ in length, or the denominator's mean is 0.

    """
    a, b = np.asarray(numerator, np.float64), np.asarray(denominator, np.float64)
    if a.size == 0 or a.shape != b.shape:
        raise ValueError(f"ratio_interval needs paired values, not {a.size} and {b.size}")
    if b.mean() == 0.0:
        raise ValueError("ratio_interval: the denominator's mean is 0")
    draws = np.random.default_rng(seed).integers(0, a.size, size=(resamples, a.size))
    below = b[draws].mean(axis=1)
    ratios = (a[draws].mean(axis=1) / np.where(below != 0.0, below, np.nan))
    ratios = ratios[np.isfinite(ratios)]
    tail = 0.5 * (1.0 - level)
    low, high = np.quantile(ratios, [tail, 1.0 - tail]) if ratios.size else (np.nan, np.nan)
    std = float(ratios.std()) if ratios.size else float("nan")
    return Interval(float(a.mean() / b.mean()), std, float(low), float(high), int(a.size), level)


def proportion_interval(successes: int, n: int, *, level: float = 0.95) -> Interval:
    """A success rate with its Wilson score interval (sound at 0 % and 100 %, unlike a bootstrap).

    Raises:
        ValueError: ``n`` is 0 or ``successes`` is outside [0, n].

    """
    if n <= 0 or not 0 <= successes <= n:
        raise ValueError(f"{successes} successes of {n} trials")
    from statistics import NormalDist

    z = NormalDist().inv_cdf(0.5 + level / 2.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return Interval(mean=p, std=float(np.sqrt(p * (1 - p))), low=float(max(0.0, centre - half)),
                    high=float(min(1.0, centre + half)), n=n, level=level)
