# @package _global_
# Table 4, w/o KPR: the shipped checkpoint deciding without its keypoint map (its weight, 1 - alpha
# - beta, set to 0 and shared out in proportion: alpha 1/3, beta 2/3; docs/baselines.md).
policy:
  alpha: 0.3333333333333333
  beta: 0.6666666666666667
