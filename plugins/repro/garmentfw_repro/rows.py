"""The paper's rows and tables: APS-Net's Tables 1-4 and folding, with the paper's numbers.

A row has a key (``apsnet``, ``apsnet_pants``, ``a04_b02``, ``fold_skirt_pipeline``, ...), the
name a user gives it in ``garmentfw report NAME=RUN_DIR``. The paper's numbers are those of
shared/reference/prior_work.md and the paper's Tables 1-4 and 7: coverage and IoU in %, KD in
the paper's unstated unit, fold success as trials (real robot).
"""

from __future__ import annotations

from garmentfw.report.catalogue import PaperNumbers, RowSpec, TableSpec
from garmentfw.report.folds import fold_key

__all__ = ["CATEGORIES", "FOLD_CONDITIONS", "PAPER_ENV_STEPS", "ROWS", "TABLES"]

PAPER_ENV_STEPS = 100_000
"""Environment steps the paper trains each method for."""

CATEGORIES = ("long_sleeve", "pants", "skirt")
"""Garment categories of the paper's tables."""

FOLD_CONDITIONS = {
    "gt_flat": "ground-truth keypoints, flat",
    "detected_flat": "detected keypoints, flat",
    "pipeline": "unfold (APS-Net), then fold with detected keypoints",
    "pipeline_gt": "unfold (APS-Net), then fold with ground-truth keypoints",
    "gt_flat_pickers": "ground-truth keypoints, flat, picker rig",
    "detected_flat_pickers": "detected keypoints, flat, picker rig",
    "pipeline_pickers": "unfold (APS-Net), then fold with detected keypoints, picker rig",
}
"""Fold condition -> its description (docs/folding.md); ``pipeline_gt`` is optional. The
``_pickers`` conditions run on the SAPIEN simulator's free pickers (``sim.rig=pickers``), the
others on its UR5s."""
PICKERS = "_pickers"
"""Suffix of the fold conditions on the picker rig."""

_PAPER_FOLD = {"long_sleeve": "12/15", "pants": "14/15", "skirt": "11/15"}


def _rows() -> dict[str, RowSpec]:
    specs = [
        RowSpec("apsnet", "APS-Net", PaperNumbers(91.1, 79.3, 1.832, 0.042)),
        RowSpec("pp", "p&p", PaperNumbers(61.3, 51.6, 2.759, 0.261)),
        RowSpec("sfling", "S-fling", PaperNumbers(80.5, 63.3, 1.892, 0.135)),
        RowSpec("flingbot", "FlingBot", PaperNumbers(80.1, 60.9, 2.084, 0.086)),
        RowSpec("cloth_funnels", "Cloth Funnels", PaperNumbers(87.2, 74.1, 1.972, 0.058)),
        RowSpec("random", "random (lower bound)", optional=True),
        RowSpec("scripted", "scripted, privileged (upper bound)", optional=True),
        RowSpec("apsnet_long_sleeve", "long sleeve", PaperNumbers(91.1, 79.3, 1.832)),
        RowSpec("apsnet_pants", "pants", PaperNumbers(91.8, 80.4, 1.819)),
        RowSpec("apsnet_skirt", "skirt", PaperNumbers(86.7, 79.6, 1.825)),
        RowSpec("a02_b02", "alpha 0.2, beta 0.2", PaperNumbers(89.9, 76.5, 1.844)),
        RowSpec("a02_b04", "alpha 0.2, beta 0.4 (default)", PaperNumbers(91.1, 79.3, 1.832)),
        RowSpec("a04_b02", "alpha 0.4, beta 0.2", PaperNumbers(90.7, 78.6, 1.841)),
        RowSpec("a04_b04", "alpha 0.4, beta 0.4", PaperNumbers(89.4, 77.5, 1.863)),
        RowSpec("a06_b02", "alpha 0.6, beta 0.2", PaperNumbers(88.7, 77.9, 1.869)),
        RowSpec("apsnet_full", "APS-Net (all parts)", PaperNumbers(91.1, 79.3, 1.832)),
        RowSpec("apsnet_no_kpr", "w/o KPR (keypoint reward)", PaperNumbers(88.2, 76.4)),
        RowSpec("apsnet_no_aom", "w/o AOM", PaperNumbers(89.5, 77.6)),
        RowSpec("apsnet_no_iou", "w/o IoU reward", PaperNumbers(90.3, 72.2)),
    ]
    for category in CATEGORIES:
        for condition, text in FOLD_CONDITIONS.items():
            real = PaperNumbers(fold=f"{_PAPER_FOLD[category]} (real robot)") if condition == "pipeline" else None
            specs.append(RowSpec(fold_key(category, condition), f"{category.replace('_', ' ')}: {text}",
                                 real, optional=condition == "pipeline_gt"))
    return {spec.key: spec for spec in specs}


ROWS: dict[str, RowSpec] = _rows()
"""Every row key -> its spec."""

TABLES: tuple[TableSpec, ...] = (
    TableSpec("table1", "Table 1: methods on long sleeves",
              "Final-step means over each run's episodes with 95 % bootstrap intervals (the eval "
              "recipe: the 50 stored hard long-sleeve test tasks, each once, 10 decisions each). The "
              "paper's numbers are its Table 1 (100,000 training steps per method).",
              tuple((k, (k,)) for k in ("apsnet", "pp", "sfling", "flingbot", "cloth_funnels",
                                        "random", "scripted"))),
    TableSpec("table2", "Table 2: APS-Net per garment category",
              "APS-Net on the 50 stored test tasks of each category (the paper: its Table 2 and, for "
              "long sleeves, Table 1, a model trained per category; the training budget says which "
              "category each row's checkpoint was trained on).",
              (("apsnet_long_sleeve", ("apsnet_long_sleeve", "apsnet")), ("apsnet_pants", ("apsnet_pants",)),
               ("apsnet_skirt", ("apsnet_skirt",)))),
    TableSpec("table3", "Table 3: the value-map weights alpha (coverage) and beta (IoU)",
              "One checkpoint evaluated with each weight setting; R_CIK always with alpha 0.2, beta "
              "0.4 so that the rows compare. The paper: its Table 3 (a model per setting).",
              (("a02_b02", ("a02_b02",)), ("a02_b04", ("a02_b04", "apsnet")), ("a04_b02", ("a04_b02",)),
               ("a04_b04", ("a04_b04",)), ("a06_b02", ("a06_b02",)))),
    TableSpec("table4", "Table 4: ablations",
              "APS-Net with one part left out; the paper gives no KD for its ablations.",
              (("apsnet_full", ("apsnet_full", "apsnet")), ("apsnet_no_kpr", ("apsnet_no_kpr",)),
               ("apsnet_no_aom", ("apsnet_no_aom",)), ("apsnet_no_iou", ("apsnet_no_iou",)))),
    TableSpec("folding", "Folding success per category",
              "Each episode's final state against its task's folded target (the flat garment folded "
              "with ground-truth keypoints); success below 0.03 m mean particle distance, 95 % Wilson "
              "intervals. The paper gives fold success on the real robot only (its Table 7).",
              tuple((fold_key(c, f), (fold_key(c, f),)) for c in CATEGORIES for f in FOLD_CONDITIONS),
              kind="fold"),
)
"""The page's tables, in order."""

