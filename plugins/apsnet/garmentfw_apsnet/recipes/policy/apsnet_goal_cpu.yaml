# APS-Net with the goal pose's mask as an input channel and the maps weighted by the variance
# their heads explain, with its shipped checkpoint (plugins/apsnet/garmentfw_apsnet/checkpoints/goal_cpu),
# trained by `garmentfw train train=apsnet_cpu policy.target_channel=true
# policy.calibrate_heads=explained "train.data=[runs/data/scripted]"` (docs/apsnet.md).
defaults:
  - apsnet
  - _self_

target_channel: true
calibrate_heads: explained
checkpoint: goal_cpu
