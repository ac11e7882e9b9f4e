# Evaluation on a stored held-out test set, as the paper reports it: every one of the 50 tasks
# once, in the set's order, 10 decisions each (an episode ends early once coverage >= 0.95).
# `garmentfw run --recipe eval policy=random task.category=pants num_workers=3`
defaults:
  - config
  - override task: stored
  - override recorder: none
  - _self_

episodes: null
max_steps: 10
snapshots: false
