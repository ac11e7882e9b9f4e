# @package _global_
# Cloth Funnels (fling and pick-and-place, reward funnels: the factorized distance decrease)
# with the budget every cpu recipe shares (recipes/train/budget_cpu.yaml): 4,500 environment
# steps on 2 rollout workers, epsilon half-life 500 steps, a 6,000-transition buffer, 1,000
# offline updates when recorded runs are given (`"train.data=[runs/data/scripted]"`; their
# steps are re-scored with this reward). `garmentfw train train=cloth_funnels_cpu`.
defaults:
  - budget_cpu
  - override /policy: cloth_funnels
  - override /reward: funnels
