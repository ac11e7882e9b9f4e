# Every run garmentfw report needs (docs/report.md), as one multirun: one job per option of
# the `repro` group (recipes/repro/*.yaml beside this file), each a row of the paper's tables on the eval recipe.
#   garmentfw run -m --recipe repro_sweep hydra/launcher=joblib           # one machine
#   garmentfw run -m --recipe repro_sweep hydra/launcher=submitit_here    # submitit, here
#   garmentfw run -m --recipe repro_sweep hydra/launcher=submitit_slurm   # a cluster
#   garmentfw report runs/repro/<date>/<time> --out runs/report
# `+repro=apsnet,pp` on the command line runs those rows only.
defaults:
  - eval
  - _self_

hydra:
  sweeper:
    params:
      +repro: >-
        apsnet,pp,sfling,flingbot,cloth_funnels,random,scripted,
        apsnet_no_kpr,apsnet_no_aom,apsnet_no_iou,
        a02_b02,a04_b02,a04_b04,a06_b02,
        apsnet_pants,apsnet_skirt,
        fold_long_sleeve_gt_flat,fold_long_sleeve_detected_flat,fold_long_sleeve_pipeline,
        fold_pants_gt_flat,fold_pants_detected_flat,fold_pants_pipeline,
        fold_skirt_gt_flat,fold_skirt_detected_flat,fold_skirt_pipeline,
        fold_long_sleeve_gt_flat_pickers,fold_long_sleeve_detected_flat_pickers,fold_long_sleeve_pipeline_pickers,
        fold_pants_gt_flat_pickers,fold_pants_detected_flat_pickers,fold_pants_pipeline_pickers,
        fold_skirt_gt_flat_pickers,fold_skirt_detected_flat_pickers,fold_skirt_pipeline_pickers
  sweep:
    dir: runs/repro/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.runtime.choices.repro}
