# @package _global_
# APS-Net's cpu preset, trained on this 2-core machine in about an hour (2 rollout workers):
# `garmentfw train` (this is its default), or `garmentfw train train=apsnet` for the paper's
# settings. The exploration schedule is shortened to the budget (epsilon from 1, half-life 500
# steps: 0.002 after 4,500); the paper's is 5,000 steps of 100,000. Every training episode is
# recorded (train.record_share). With recorded runs (`"train.data=[runs/data/scripted]"`) the
# learner first makes offline_updates updates on them; the shipped checkpoint was trained so.
defaults:
  - override /policy: apsnet
  - override /task: crumpled

policy:
  preset: cpu
  threads: 1
  epsilon_half_life_steps: 500
max_steps: 10
num_workers: 2
snapshots: false
train:
  env_steps: 4500
  batch_size: 32
  updates_per_step: 0.5
  warmup_steps: 100
  buffer_capacity: 6000
  offline_updates: 1000
  push_every_updates: 10
  checkpoint_every_episodes: 20
