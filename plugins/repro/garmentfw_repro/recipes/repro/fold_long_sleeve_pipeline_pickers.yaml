# @package _global_
# Folding, long sleeve: unfold with APS-Net, then fold with detected keypoints, on the picker rig.
defaults:
  - part/unfold_fold

task:
  category: long_sleeve
policy:
  keypoints: {name: deeplab, checkpoint: cpu}
sim:
  rig: pickers
