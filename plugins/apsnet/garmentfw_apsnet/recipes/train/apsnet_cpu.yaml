# @package _global_
# APS-Net's cpu preset, trained on this 2-core machine in about an hour (2 rollout workers):
# `garmentfw train` (this is its default), or `garmentfw train train=apsnet` for the paper's
# settings. The budget is the one every cpu recipe shares (recipes/train/budget_cpu.yaml):
# exploration shortened to it (epsilon from 1, half-life 500 steps: 0.002 after 4,500; the
# paper's is 5,000 steps of 100,000). Every training episode is recorded (train.record_share).
# With recorded runs (`"train.data=[runs/data/scripted]"`) the learner first makes
# offline_updates updates on them; the shipped checkpoint was trained so.
defaults:
  - budget_cpu
  - override /policy: apsnet
