# @package _global_
# The equal budget of every learned method's cpu recipe (`train=<method>_cpu`), one rule for all:
# 4,500 environment steps of 10 decisions per episode on crumpled garments, 2 rollout workers,
# one update per two steps (batch 32), exploration from 1 with a half-life of 500 steps, a
# 6,000-transition buffer, and 1,000 offline updates when `train.data` names recorded runs.
# A method's recipe selects its policy (and reward) and takes these settings as its first default.
defaults:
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
