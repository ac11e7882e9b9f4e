# @package _global_
# p&p (APS-Net, pick-and-place only) with the paper's settings (train/apsnet.yaml):
# `garmentfw train train=pp num_workers=16 ray_address=auto`.
defaults:
  - apsnet
  - _self_

policy:
  primitives: [pick_place]
