# @package _global_
# FlingBot (fling only, reward coverage: the change of C / C_max) with the budget every cpu
# recipe shares (recipes/train/budget_cpu.yaml): 4,500 environment steps on 2 rollout workers,
# epsilon half-life 500 steps, a 6,000-transition buffer, 1,000 offline updates when recorded
# runs are given (`"train.data=[runs/data/scripted]"`; their steps are re-scored with this
# reward). `garmentfw train train=flingbot_cpu`.
defaults:
  - budget_cpu
  - override /policy: flingbot
  - override /reward: coverage
