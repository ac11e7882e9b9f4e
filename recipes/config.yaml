# The default recipe: unfold crumpled garments and record every episode.
# Swap any component with a one-word override, e.g. `garmentfw run policy=scripted`.
defaults:
  - garmentfw_run_schema
  - sim: sapien_cloth
  - task: crumpled
  - policy: apsnet_cpu
  - reward: cik
  - recorder: mcap
  - primitive@primitives.fling: fling
  - primitive@primitives.pick_place: pick_place
  - _self_

seed: 0
episodes: 2
max_steps: 3
success: {metric: coverage, threshold: 0.95}  # an episode ends once coverage >= 0.95
dense: false
snapshots: true
metrics: [unfold]

hydra:
  run:
    dir: runs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: runs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_seed${seed}
  job:
    chdir: false
