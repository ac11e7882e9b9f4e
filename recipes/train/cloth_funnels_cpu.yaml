# @package _global_
# Cloth Funnels (fling and pick-and-place, reward funnels: the factorized distance decrease)
# with the budget of APS-Net's cpu recipe (recipes/train/apsnet_cpu.yaml): 4,500 environment
# steps on 2 rollout workers, epsilon half-life 500 steps, a 6,000-transition buffer, 1,000
# offline updates when recorded runs are given (`"train.data=[runs/data/scripted]"`; their
# steps are re-scored with this reward). `garmentfw train train=cloth_funnels_cpu`.
defaults:
  - override /policy: cloth_funnels
  - override /task: crumpled
  - override /reward: funnels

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
