# S-fling with its shipped checkpoint (plugins/apsnet/garmentfw_apsnet/checkpoints/sfling_cpu),
# trained by `garmentfw train train=sfling_cpu` with APS-Net's budget.
defaults:
  - sfling
  - _self_

checkpoint: sfling_cpu
