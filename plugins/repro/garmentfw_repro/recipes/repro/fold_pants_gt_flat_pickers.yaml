# @package _global_
# Folding, pants: the flat garment folded with ground-truth keypoints (the fold targets), on the picker rig.
defaults:
  - part/unfold_fold

task:
  category: pants
  flat: true
policy:
  max_unfold_steps: 0
sim:
  rig: pickers
