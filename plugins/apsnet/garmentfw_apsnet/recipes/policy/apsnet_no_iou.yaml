# APS-Net ablation w/o IoU reward (no IoU encoder), as one word: `policy=apsnet_no_iou`.
# Add `policy.checkpoint=cpu` (or a path) to evaluate trained weights with it.
defaults:
  - apsnet
  - _self_

iou_reward: false
