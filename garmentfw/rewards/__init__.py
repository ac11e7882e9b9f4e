"""Factorised rewards: APS-Net's ``R_CIK``, FlingBot's coverage change, Cloth Funnels' distance.

Every reward returns its weighted value and every raw term beside it (logged in
:class:`garmentfw.types.StepRecord.reward_terms`).
"""

from garmentfw.rewards.config import CIKRewardConfig, CoverageRewardConfig, FunnelsRewardConfig
from garmentfw.rewards.rewards import CIKReward, CoverageReward, FunnelsReward, NoReward
from garmentfw.rewards.terms import cik_terms, keypoint_term, numeric_terms, weighted_cik

__all__ = [
    "CIKReward",
    "CIKRewardConfig",
    "CoverageReward",
    "CoverageRewardConfig",
    "FunnelsReward",
    "FunnelsRewardConfig",
    "NoReward",
    "cik_terms",
    "keypoint_term",
    "numeric_terms",
    "weighted_cik",
]
