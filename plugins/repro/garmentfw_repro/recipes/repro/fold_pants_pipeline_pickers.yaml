# @package _global_
# Folding, pants: unfold with APS-Net, then fold with detected keypoints, on the picker rig.
defaults:
  - part/unfold_fold

task:
  category: pants
policy:
  keypoints: {name: deeplab, checkpoint: cpu}
sim:
  rig: pickers
