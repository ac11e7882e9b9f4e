# @package _global_
# Folding, pants: the flat garment folded with detected keypoints, on the picker rig.
defaults:
  - part/unfold_fold

task:
  category: pants
  flat: true
policy:
  max_unfold_steps: 0
  keypoints: {name: deeplab, checkpoint: cpu}
sim:
  rig: pickers
