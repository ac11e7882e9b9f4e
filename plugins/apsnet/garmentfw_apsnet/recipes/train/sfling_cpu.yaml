# @package _global_
# S-fling (APS-Net, fling only) with the budget of APS-Net's cpu recipe (train/apsnet_cpu.yaml):
# `garmentfw train train=sfling_cpu`; with `"train.data=[runs/data/scripted]"` the offline
# updates use the recorded steps of its primitive only.
defaults:
  - apsnet_cpu
  - _self_

policy:
  primitives: [fling]
