"""The built-in rewards (:class:`garmentfw.core.Reward`).

Each returns the weighted reward of a transition and every raw term beside it.
"""

from __future__ import annotations

from collections.abc import Mapping

from garmentfw.metrics import CoverageMetric, DeformableDistanceMetric
from garmentfw.rewards.config import CIKRewardConfig, CoverageRewardConfig, FunnelsRewardConfig
from garmentfw.rewards.terms import cik_terms
from garmentfw.types import Observation, TaskSpec

__all__ = ["CIKReward", "CoverageReward", "FunnelsReward", "NoReward"]


class CIKReward:
    """APS-Net's ``R_CIK`` (or its change ``delta R_CIK``), made of the coverage, IoU and keypoint metrics.

    Terms: ``r_c``, ``r_i``, ``r_k``, ``r_k_raw``, ``r_cik`` of the state after the action, the
    same with the suffix ``_before``, and ``delta_r_c``, ``delta_r_i``, ``delta_r_k``,
    ``delta_r_cik``.
    """

    def __init__(self, config: CIKRewardConfig | None = None) -> None:
        self.config = config or CIKRewardConfig()  # the weights are checked by the config

    def terms(self, task: TaskSpec, observation: Observation) -> dict[str, float]:
        """Raw terms of one state."""
        c = self.config
        return cik_terms(task, observation, alpha=c.alpha, beta=c.beta,
                         keypoint_length_m=c.keypoint_length_m,
                         clip_keypoint_term=c.clip_keypoint_term,
                         keypoint_symmetry=c.keypoint_symmetry)

    def __call__(
        self, task: TaskSpec, before: Observation, after: Observation
    ) -> tuple[float, Mapping[str, float]]:
        """Return the reward of ``before -> after`` and its raw terms."""
        now, then = self.terms(task, after), self.terms(task, before)
        terms = dict(now)
        terms.update({f"{k}_before": v for k, v in then.items()})
        terms.update({f"delta_{k}": now[k] - then[k] for k in ("r_c", "r_i", "r_k", "r_cik")})
        reward = terms["delta_r_cik"] if self.config.delta else terms["r_cik"]
        return reward, terms


class CoverageReward:
    """FlingBot's reward: the change of the ``coverage`` metric (``C / C_max``).

    Terms: ``coverage``, ``coverage_before``, ``delta_coverage``.
    """

    def __init__(self, config: CoverageRewardConfig | None = None) -> None:
        self.config = config or CoverageRewardConfig()
        self.metric = CoverageMetric()

    def __call__(
        self, task: TaskSpec, before: Observation, after: Observation
    ) -> tuple[float, Mapping[str, float]]:
        """Return the reward of ``before -> after`` and its raw terms."""
        now = self.metric(task, after)["coverage"]
        then = self.metric(task, before)["coverage"]
        terms = {"coverage": now, "coverage_before": then, "delta_coverage": now - then}
        return (now - then if self.config.delta else now), terms


class FunnelsReward:
    """Cloth Funnels' reward: the decrease of ``w d_deformable + (1 - w) d_rigid``.

    The distances are the ``deformable_distance`` metric's (configured by ``config.distance``).
    Terms: ``deformable``, ``rigid``, ``weighted`` after the action, the same with ``_before``,
    and ``deformable_decrease``, ``rigid_decrease`` (before minus after: what Cloth Funnels'
    deformable and rigid encoders regress).
    """

    def __init__(self, config: FunnelsRewardConfig | None = None) -> None:
        self.config = config or FunnelsRewardConfig()
        self.metric = DeformableDistanceMetric(self.config.distance)

    def distances(self, task: TaskSpec, observation: Observation) -> tuple[float, float, float]:
        """(deformable, rigid, weighted) distance of one state (dimensionless)."""
        values = self.metric(task, observation)
        deform, rigid = values["deformable_distance"], values["rigid_distance"]
        w = self.config.deformable_weight
        return deform, rigid, w * deform + (1 - w) * rigid

    def __call__(
        self, task: TaskSpec, before: Observation, after: Observation
    ) -> tuple[float, Mapping[str, float]]:
        """Return the reward of ``before -> after`` and its raw terms."""
        deform, rigid, weighted = self.distances(task, after)
        deform_before, rigid_before, weighted_before = self.distances(task, before)
        terms = {
            "deformable": deform,
            "rigid": rigid,
            "weighted": weighted,
            "deformable_before": deform_before,
            "rigid_before": rigid_before,
            "weighted_before": weighted_before,
            "deformable_decrease": deform_before - deform,
            "rigid_decrease": rigid_before - rigid,
        }
        return weighted_before - weighted, terms


class NoReward:
    """``reward=none``: every transition scores 0, with no terms (runs measured by metrics only)."""

    def __call__(
        self, task: TaskSpec, before: Observation, after: Observation
    ) -> tuple[float, Mapping[str, float]]:
        """Return ``(0.0, {})``."""
        return 0.0, {}
