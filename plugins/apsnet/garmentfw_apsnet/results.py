"""The result table of evaluation runs: ``python -m garmentfw_apsnet.results NAME=RUN_DIR ...``.

For each finished run (``garmentfw eval``): the final-step mean coverage, IoU and keypoint
distance with their 95 % intervals (``metrics.json``), and ``R_CIK`` of each episode's final
state, ``alpha r_c + beta r_i + (1 - alpha - beta) r_k`` with ``r_k = -kd_norm`` clipped to
[-1, 0] (alpha 0.2, beta 0.4, as ``CIKReward``), its mean and a percentile-bootstrap 95 %
interval (10,000 resamplings, seed 0). Prints a Markdown table.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

__all__ = ["main", "r_cik", "row"]

ALPHA, BETA = 0.2, 0.4


def r_cik(final: dict[str, float]) -> float:
    """``R_CIK`` of a final state from its metrics (dimensionless)."""
    r_k = max(-float(final["kd_norm"]), -1.0)
    return ALPHA * final["coverage"] + BETA * final["iou"] + (1 - ALPHA - BETA) * r_k


def _interval(values: np.ndarray) -> tuple[float, float]:
    rng = np.random.default_rng(0)
    means = rng.choice(values, (10_000, len(values)), replace=True).mean(1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def row(name: str, run_dir: str | Path) -> str:
    """One Markdown table row of a run."""
    summary = json.loads((Path(run_dir) / "metrics.json").read_text())
    cells = [name, str(len(summary["episodes"]))]
    for key in ("coverage", "iou", "kd"):
        v = summary["final"][key]
        cells.append(f"{v['mean']:.3f} [{v['low']:.3f}, {v['high']:.3f}]")
    values = np.array([r_cik(e["final"]) for e in summary["episodes"]])
    low, high = _interval(values)
    cells.append(f"{values.mean():.3f} [{low:.3f}, {high:.3f}]")
    return "| " + " | ".join(cells) + " |"


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", metavar="NAME=RUN_DIR")
    args = parser.parse_args(argv)
    rows = []
    for item in args.runs:
        name, _, path = item.partition("=")
        if not (Path(path) / "metrics.json").is_file():
            print(f"error: {path!r} has no metrics.json; give NAME=RUN_DIR of a finished "
                  "garmentfw eval run (NAME without '=')", file=sys.stderr)
            return 2
        rows.append(row(name, path))
    print("| policy | episodes | coverage | IoU | kd (m) | R_CIK |")
    print("|---|---|---|---|---|---|")
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
