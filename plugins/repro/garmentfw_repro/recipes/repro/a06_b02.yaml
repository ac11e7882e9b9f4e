# @package _global_
# Table 3: alpha 0.6, beta 0.2 (the shipped checkpoint, weights changed at decision time).
defaults:
  - /weights: a06_b02
