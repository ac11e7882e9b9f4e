# @package _global_
# What recipes/unfold_fold.yaml adds to the eval recipe (docs/folding.md), for the fold rows of
# the repro group (plugins/repro/tests/test_repro.py checks that each row composes to the config of the
# docs' own unfold_fold command).
defaults:
  - /primitive@primitives.fold_step: fold_step
  - /policy@policy.unfold: apsnet_cpu
  - override /policy: unfold_fold
  - override /recorder: mcap

policy:
  category: ${task.category}
max_steps: 13
success: {metric: ""}
on_diverge: stop
