# APS-Net with its shipped `cpu` checkpoint (plugins/apsnet/garmentfw_apsnet/checkpoints/cpu):
# the default recipe's policy. `policy=apsnet policy.checkpoint=PATH` loads another.
defaults:
  - apsnet
  - _self_

checkpoint: cpu
