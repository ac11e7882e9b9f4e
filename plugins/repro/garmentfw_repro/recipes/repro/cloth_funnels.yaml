# @package _global_
# Table 1: Cloth Funnels with its shipped checkpoint (docs/baselines.md), recorded so that the report shows its median episode.
defaults:
  - override /policy: cloth_funnels_cpu
  - override /recorder: mcap
