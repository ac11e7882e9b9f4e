# @package _global_
# Table 1: p&p with its shipped checkpoint (docs/baselines.md), recorded so that the report shows its median episode.
defaults:
  - override /policy: pp_cpu
  - override /recorder: mcap
