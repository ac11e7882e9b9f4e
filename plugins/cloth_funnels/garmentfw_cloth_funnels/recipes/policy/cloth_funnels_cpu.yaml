# cloth_funnels with its shipped `cpu` checkpoint (plugins/cloth_funnels/garmentfw_cloth_funnels/checkpoints/cpu),
# trained by `garmentfw train train=cloth_funnels_cpu` with APS-Net's budget.
defaults:
  - cloth_funnels
  - _self_

checkpoint: cpu
