# @package _global_
# The paper's Table 3 cell alpha=0.2, beta=0.4: the policy's value-map weights and the reward's.
policy:
  alpha: 0.2
  beta: 0.4
reward:
  alpha: 0.2
  beta: 0.4
