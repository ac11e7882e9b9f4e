# @package _global_
# Table 1: FlingBot with its shipped checkpoint (docs/baselines.md), recorded so that the report shows its median episode.
defaults:
  - override /policy: flingbot_cpu
  - override /recorder: mcap
