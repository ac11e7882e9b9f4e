"""The built-in rewards (:class:`garmentfw.core.Reward`).

Each returns the weighted reward of a transition and every raw term beside it.
"""

from __future__ import annotations

from collections.abc import Mapping

from garmentfw.errors import ConfigError
from garmentfw.metrics.image import coverage
from garmentfw.metrics.observation import require_state, require_target
from garmentfw.metrics.particles import deformable_distance
from garmentfw.rewards.config import CIKRewardConfig, CoverageRewardConfig, FunnelsRewardConfig
from garmentfw.rewards.terms import cik_terms
from garmentfw.types import Observation, TaskSpec

__all__ = ["CIKReward", "CoverageReward", "FunnelsReward"]


class CIKReward:
    """APS-Net's ``R_CIK`` (or its change ``delta R_CIK``).

    Terms: ``r_c``, ``r_i``, ``r_k``, ``r_k_raw``, ``r_cik`` of the state after the action, the
    same with the suffix ``_before``, and ``delta_r_c``, ``delta_r_i``, ``delta_r_k``,
    ``delta_r_cik``.
    """

    def __init__(self, config: CIKRewardConfig | None = None) -> None:
        self.config = config or CIKRewardConfig()
        c = self.config
        if not (0.0 <= c.alpha <= 1.0 and 0.0 <= c.beta <= 1.0 and c.alpha + c.beta <= 1.0):
            raise ConfigError(
                f"reward weights alpha={c.alpha}, beta={c.beta} must lie in [0, 1] with "
                "alpha + beta <= 1 (the keypoint weight is 1 - alpha - beta)"
            )

    def terms(self, observation: Observation) -> dict[str, float]:
        """Raw terms of one state."""
        c = self.config
        return cik_terms(
            observation,
            alpha=c.alpha,
            beta=c.beta,
            keypoint_length_m=c.keypoint_length_m,
            clip_keypoint_term=c.clip_keypoint_term,
        )

    def __call__(
        self, task: TaskSpec, before: Observation, after: Observation
    ) -> tuple[float, Mapping[str, float]]:
        """Return the reward of ``before -> after`` and its raw terms."""
        now, then = self.terms(after), self.terms(before)
        terms = dict(now)
        terms.update({f"{k}_before": v for k, v in then.items()})
        terms.update({f"delta_{k}": now[k] - then[k] for k in ("r_c", "r_i", "r_k", "r_cik")})
        reward = terms["delta_r_cik"] if self.config.delta else terms["r_cik"]
        return reward, terms


class CoverageReward:
    """FlingBot's reward: the change of coverage ``C / C_max``.

    Terms: ``coverage``, ``coverage_before``, ``delta_coverage``.
    """

    def __init__(self, config: CoverageRewardConfig | None = None) -> None:
        self.config = config or CoverageRewardConfig()

    def __call__(
        self, task: TaskSpec, before: Observation, after: Observation
    ) -> tuple[float, Mapping[str, float]]:
        """Return the reward of ``before -> after`` and its raw terms."""
        now = coverage(after.mask, after.camera, require_target(after).flat_area_m2)
        then = coverage(before.mask, before.camera, require_target(before).flat_area_m2)
        terms = {"coverage": now, "coverage_before": then, "delta_coverage": now - then}
        return (now - then if self.config.delta else now), terms


class FunnelsReward:
    """Cloth Funnels' reward: the decrease of ``w d_deformable + (1 - w) d_rigid``.

    Terms: ``deformable``, ``rigid``, ``weighted`` after the action, ``weighted_before``.
    """

    def __init__(self, config: FunnelsRewardConfig | None = None) -> None:
        self.config = config or FunnelsRewardConfig()

    def _weighted(self, observation: Observation) -> tuple[float, float, float]:
        state, target = require_state(observation), require_target(observation)
        result = deformable_distance(
            state.particle_positions,
            target.particle_positions,
            target.flat_area_m2,
            inlier_fraction=self.config.inlier_fraction,
        )
        w = self.config.deformable_weight
        return result.deformable, result.rigid, w * result.deformable + (1 - w) * result.rigid

    def __call__(
        self, task: TaskSpec, before: Observation, after: Observation
    ) -> tuple[float, Mapping[str, float]]:
        """Return the reward of ``before -> after`` and its raw terms."""
        deform, rigid, weighted = self._weighted(after)
        weighted_before = self._weighted(before)[2]
        terms = {
            "deformable": deform,
            "rigid": rigid,
            "weighted": weighted,
            "weighted_before": weighted_before,
        }
        return weighted_before - weighted, terms
