# @package _global_
# Table 4, w/o AOM: the shipped checkpoint with fling grasps not snapped to the shoulders.
defaults:
  - override /policy: apsnet_no_aom

policy:
  checkpoint: cpu
