# @package _global_
# Table 1: the random policy (a lower bound) (docs/baselines.md), recorded so that the report shows its median episode.
defaults:
  - override /policy: random
  - override /recorder: mcap
