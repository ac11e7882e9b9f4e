# The paper's p&p baseline: APS-Net restricted to pick-and-place (its fling decoder masked out),
# as one word: `policy=pp`. `policy=pp_cpu` loads its shipped checkpoint.
defaults:
  - apsnet
  - _self_

primitives: [pick_place]
