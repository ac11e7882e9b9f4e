# Unfold, then fold (docs/folding.md): the stored test tasks of task.category, each once; the
# unfolding policy (APS-Net's shipped checkpoint; swap it with `policy@policy.unfold=random`,
# or any option of the policy group) acts until coverage reaches
# policy.coverage_threshold or for policy.max_unfold_steps decisions, then the folder plans its
# fold steps from the keypoints (policy.keypoints: privileged, or {name: deeplab, checkpoint: cpu})
# and the episode ends after the last one. Every episode is recorded: its MCAP shows both phases.
# `garmentfw run --recipe unfold_fold task.category=long_sleeve num_workers=2`
defaults:
  - eval
  - primitive@primitives.fold_step: fold_step
  - /policy@policy.unfold: apsnet_cpu
  - override /policy: unfold_fold
  - override /recorder: mcap
  - _self_

policy:
  category: ${task.category}
max_steps: 13  # 10 unfolding decisions and up to 3 fold steps
success: {metric: ""}  # the episode ends when the folds are done, not at a coverage
on_diverge: stop  # a fold that makes the cloth diverge fails that episode, not the run
