# @package _global_
# Folding, skirt: the flat garment folded with detected keypoints, on the picker rig.
defaults:
  - part/unfold_fold

task:
  category: skirt
  flat: true
policy:
  max_unfold_steps: 0
  keypoints: {name: deeplab, checkpoint: cpu}
sim:
  rig: pickers
