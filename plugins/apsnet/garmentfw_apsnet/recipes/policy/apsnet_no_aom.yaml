# APS-Net ablation w/o AOM (fling grasps not snapped to the shoulders), as one word: `policy=apsnet_no_aom`.
# Add `policy.checkpoint=cpu` (or a path) to evaluate trained weights with it.
defaults:
  - apsnet
  - _self_

aom: false
