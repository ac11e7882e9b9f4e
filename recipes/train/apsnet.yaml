# @package _global_
# APS-Net with the paper's settings (Appendix E): the paper-size network, Adam lr 1e-3,
# 100,000 environment steps with one update each, epsilon from 1 with a half-life of 5,000
# steps, batch 32. Meant for a GPU (`policy.device=auto` takes CUDA when present) and many
# workers: `garmentfw train train=apsnet num_workers=16 ray_address=auto`.
defaults:
  - override /policy: apsnet
  - override /task: crumpled

policy:
  preset: paper
  learning_rate: 0.001
max_steps: 10
num_workers: 2
snapshots: false
train:
  env_steps: 100000
  batch_size: 32
  updates_per_step: 1.0
  warmup_steps: 256
  buffer_capacity: 10000
  buffer_on_disk: true
  push_every_updates: 20
  checkpoint_every_episodes: 100
