# @package _global_
# APS-Net with the paper's settings (Appendix E; the budget is recipes/train/budget_paper.yaml):
# the paper-size network, Adam lr 1e-3, 100,000 environment steps with one update each, epsilon
# from 1 with a half-life of 5,000 steps, batch 32. Meant for a GPU (`policy.device=auto` takes
# CUDA when present) and many workers: `garmentfw train train=apsnet num_workers=16 ray_address=auto`.
defaults:
  - budget_paper
  - override /policy: apsnet
