# @package _global_
# Folding, skirt: unfold with APS-Net, then fold with detected keypoints.
defaults:
  - part/unfold_fold

task:
  category: skirt
policy:
  keypoints: {name: deeplab, checkpoint: cpu}
