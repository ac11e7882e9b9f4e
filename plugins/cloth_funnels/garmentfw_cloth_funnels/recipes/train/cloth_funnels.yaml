# @package _global_
# Cloth Funnels (fling and pick-and-place, reward funnels: the factorized distance decrease)
# with the paper's budget that every paper recipe shares (recipes/train/budget_paper.yaml): the
# paper-size network, 100,000 environment steps with one update each, epsilon half-life 5,000
# steps, batch 32. For a GPU and many workers:
# `garmentfw train train=cloth_funnels num_workers=16 ray_address=auto`.
defaults:
  - budget_paper
  - override /policy: cloth_funnels
  - override /reward: funnels
