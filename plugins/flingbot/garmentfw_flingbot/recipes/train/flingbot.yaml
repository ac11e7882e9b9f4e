# @package _global_
# FlingBot (fling only, reward coverage: the change of C / C_max) with the paper's budget that
# every paper recipe shares (recipes/train/budget_paper.yaml): the paper-size network, 100,000
# environment steps with one update each, epsilon half-life 5,000 steps, batch 32. For a GPU and
# many workers: `garmentfw train train=flingbot num_workers=16 ray_address=auto`.
defaults:
  - budget_paper
  - override /policy: flingbot
  - override /reward: coverage
