# @package _global_
# The paper's training budget, shared by every learned method's paper recipe (`train=<method>`):
# the paper preset, 100,000 environment steps of 10 decisions per episode on crumpled garments,
# one update per step (batch 32, Adam 1e-3), a 10,000-transition buffer kept on disk.
defaults:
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
