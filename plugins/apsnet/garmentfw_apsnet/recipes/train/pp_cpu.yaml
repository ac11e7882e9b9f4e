# @package _global_
# p&p (APS-Net, pick-and-place only) with the budget of APS-Net's cpu recipe (train/apsnet_cpu.yaml):
# `garmentfw train train=pp_cpu`; with `"train.data=[runs/data/scripted]"` the offline
# updates use the recorded steps of its primitive only.
defaults:
  - apsnet_cpu
  - _self_

policy:
  primitives: [pick_place]
