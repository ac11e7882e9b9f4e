# @package _global_
# FlingBot (fling only, reward coverage: the change of C / C_max)
# with the settings of APS-Net's paper recipe (recipes/train/apsnet.yaml): the paper-size
# network, 100,000 environment steps with one update each, epsilon half-life 5,000 steps,
# batch 32. For a GPU and many workers: `garmentfw train train=flingbot num_workers=16 ray_address=auto`.
defaults:
  - override /policy: flingbot
  - override /task: crumpled
  - override /reward: coverage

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
