# The paper's S-fling baseline: APS-Net restricted to the fling (its pick-and-place decoder
# masked out), as one word: `policy=sfling`. `policy=sfling_cpu` loads its shipped checkpoint.
defaults:
  - apsnet
  - _self_

primitives: [fling]
