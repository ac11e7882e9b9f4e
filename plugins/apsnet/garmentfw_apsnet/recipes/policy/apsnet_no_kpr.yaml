# APS-Net ablation w/o KPR (no keypoint encoder; its weight shared out in proportion), as one word: `policy=apsnet_no_kpr`.
# Add `policy.checkpoint=cpu` (or a path) to evaluate trained weights with it.
defaults:
  - apsnet
  - _self_

keypoint_reward: false
