# @package _global_
# Table 1: S-fling with its shipped checkpoint (docs/baselines.md), recorded so that the report shows its median episode.
defaults:
  - override /policy: sfling_cpu
  - override /recorder: mcap
