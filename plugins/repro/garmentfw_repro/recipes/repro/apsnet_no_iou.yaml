# @package _global_
# Table 4, w/o IoU reward: the shipped checkpoint deciding without its IoU map (beta set to 0,
# its weight shared out in proportion: alpha 1/3; docs/baselines.md).
policy:
  alpha: 0.3333333333333333
  beta: 0
