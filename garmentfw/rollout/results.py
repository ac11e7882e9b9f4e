"""The result table of evaluation runs (``garmentfw results NAME=RUN_DIR ...``).

For each finished run (``garmentfw eval``): its episodes, the final-step mean coverage, IoU and
keypoint distance with their 95 % intervals (``metrics.json``), ``R_CIK`` of each episode's
final state, ``alpha r_c + beta r_i + (1 - alpha - beta) r_k`` with ``r_k = -kd_norm`` clipped
to [-1, 0] (alpha 0.2, beta 0.4, as ``CIKReward``), its mean and a percentile-bootstrap 95 %
interval (10,000 resamplings, seed 0), and the share of flings among its steps. With
``paper=True`` a last column gives the paper's Table 1 (or Table 4) numbers of the row's name
(:data:`PAPER`), coverage and IoU in %, KD in the paper's unstated unit.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from garmentfw.errors import ConfigError

__all__ = ["PAPER", "r_cik", "row", "table"]

ALPHA, BETA = 0.2, 0.4

PAPER: dict[str, tuple[float, float, float | None]] = {
    "apsnet": (91.1, 79.3, 1.832),
    "apsnet_no_kpr": (88.2, 76.4, None),
    "apsnet_no_aom": (89.5, 77.6, None),
    "apsnet_no_iou": (90.3, 72.2, None),
    "pp": (61.3, 51.6, 2.759),
    "sfling": (80.5, 63.3, 1.892),
    "flingbot": (80.1, 60.9, 2.084),
    "cloth_funnels": (87.2, 74.1, 1.972),
}
"""Row name -> the paper's (Cov %, IoU %, KD) on long sleeves in simulation (Tables 1 and 4;
the ablations' KD is not given)."""


def r_cik(final: dict[str, float]) -> float:
    """``R_CIK`` of a final state from its metrics (dimensionless)."""
    r_k = max(-float(final["kd_norm"]), -1.0)
    return ALPHA * final["coverage"] + BETA * final["iou"] + (1 - ALPHA - BETA) * r_k


def _interval(values: np.ndarray) -> tuple[float, float]:
    rng = np.random.default_rng(0)
    means = rng.choice(values, (10_000, len(values)), replace=True).mean(1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def _paper(name: str) -> str:
    base = name.removesuffix("_cpu")
    if base not in PAPER:
        return ""
    cov, iou, kd = PAPER[base]
    return f"{cov:.1f} / {iou:.1f} / {kd:.3f}" if kd is not None else f"{cov:.1f} / {iou:.1f} / -"


def row(name: str, run_dir: str | Path, *, paper: bool = False) -> str:
    """One Markdown table row of a run."""
    summary = json.loads((Path(run_dir) / "metrics.json").read_text())
    cells = [name, str(len(summary["episodes"]))]
    for key in ("coverage", "iou", "kd"):
        v = summary["final"][key]
        cells.append(f"{v['mean']:.3f} [{v['low']:.3f}, {v['high']:.3f}]")
    values = np.array([r_cik(e["final"]) for e in summary["episodes"]])
    low, high = _interval(values)
    cells.append(f"{values.mean():.3f} [{low:.3f}, {high:.3f}]")
    kinds = [kind for e in summary["episodes"] for kind in e.get("primitives", [])]
    cells.append(f"{100.0 * kinds.count('fling') / len(kinds):.0f}" if kinds else "-")
    if paper:
        cells.append(_paper(name))
    return "| " + " | ".join(cells) + " |"


def table(runs: Sequence[str], *, paper: bool = False) -> str:
    """The Markdown table of ``NAME=RUN_DIR`` items, one row each, in the given order.

    Raises:
        ConfigError: An item is not ``NAME=RUN_DIR`` of a finished evaluation run.

    """
    rows = []
    for item in runs:
        name, _, path = item.partition("=")
        if not name or not (Path(path) / "metrics.json").is_file():
            raise ConfigError(f"{item!r}: {path!r} has no metrics.json; give NAME=RUN_DIR of a "
                              "finished garmentfw eval run (NAME without '=')")
        rows.append(row(name, path, paper=paper))
    head = "| policy | episodes | coverage | IoU | kd (m) | R_CIK | flings (%) |"
    rule = "|---|---|---|---|---|---|---|"
    if paper:
        head, rule = head + " paper: Cov / IoU / KD |", rule + "---|"
    return "\n".join([head, rule, *rows])
