# @package _global_
# Table 1: APS-Net with its shipped cpu checkpoint (docs/baselines.md), recorded so that the report shows its median episode.
defaults:
  - override /policy: apsnet_cpu
  - override /recorder: mcap
