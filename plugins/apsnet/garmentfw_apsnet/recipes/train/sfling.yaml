# @package _global_
# S-fling (APS-Net, fling only) with the paper's settings (train/apsnet.yaml):
# `garmentfw train train=sfling num_workers=16 ray_address=auto`.
defaults:
  - apsnet
  - _self_

policy:
  primitives: [fling]
