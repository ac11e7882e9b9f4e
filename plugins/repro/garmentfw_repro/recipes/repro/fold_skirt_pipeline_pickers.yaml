# @package _global_
# Folding, skirt: unfold with APS-Net, then fold with detected keypoints, on the picker rig.
defaults:
  - part/unfold_fold

task:
  category: skirt
policy:
  keypoints: {name: deeplab, checkpoint: cpu}
sim:
  rig: pickers
