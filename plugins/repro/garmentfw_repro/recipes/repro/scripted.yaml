# @package _global_
# Table 1: the privileged scripted expert (an upper bound) (docs/baselines.md), recorded so that the report shows its median episode.
defaults:
  - override /policy: scripted
  - override /recorder: mcap
