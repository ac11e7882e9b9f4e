# @package _global_
# Folding, skirt: the flat garment folded with ground-truth keypoints (the fold targets).
defaults:
  - part/unfold_fold

task:
  category: skirt
  flat: true
policy:
  max_unfold_steps: 0
