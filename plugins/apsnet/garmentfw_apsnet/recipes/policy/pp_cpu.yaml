# p&p with its shipped checkpoint (plugins/apsnet/garmentfw_apsnet/checkpoints/pp_cpu),
# trained by `garmentfw train train=pp_cpu` with APS-Net's budget.
defaults:
  - pp
  - _self_

checkpoint: pp_cpu
