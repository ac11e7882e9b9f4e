# flingbot with its shipped `cpu` checkpoint (plugins/flingbot/garmentfw_flingbot/checkpoints/cpu),
# trained by `garmentfw train train=flingbot_cpu` with APS-Net's budget.
defaults:
  - flingbot
  - _self_

checkpoint: cpu
