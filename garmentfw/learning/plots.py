"""Training curves of ``garmentfw train`` runs, from their ``train_log.jsonl``.

``python -m garmentfw.learning.plots RUN_DIR OUT.png``: panels over environment steps, the
final coverage of each training episode (dots) with its moving mean, the mean loss of each
episode's updates (per encoder when the learner reports them), epsilon, and (when the run held
transitions out) each head's held-out MSE over the mean predictor's
(:mod:`garmentfw.learning.heldout`; below 1 the head learned something).

``python -m garmentfw.learning.plots --compare NAME=RUN_DIR[,RESUMED_DIR] ... OUT.png``: one
panel, the moving mean of the training episodes' final coverage of each named run (a run and
the runs that resumed it, in order), over environment steps.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["main", "plot_comparison", "plot_training", "read_log", "save_figure"]


def read_log(run_dir: str | Path) -> list[dict]:
    """The rows of a run's ``train_log.jsonl``."""
    path = Path(run_dir) / "train_log.jsonl"
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def _moving(values: np.ndarray, window: int) -> np.ndarray:
    kernel = np.ones(min(window, len(values))) / min(window, len(values))
    return np.convolve(values, kernel, mode="valid")


def save_figure(fig: Any, out: str | Path) -> Path:
    """Write a figure as a PNG at ``out`` (folders made) and close it."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


def plot_training(run_dir: str | Path, out: str | Path, *, window: int = 20) -> Path:
    """Write the curves of ``run_dir`` as a PNG at ``out``; returns its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_log(run_dir)
    if not rows:
        raise ValueError(f"{run_dir}: train_log.jsonl holds no episode")
    steps = np.array([r["env_steps"] for r in rows], float)
    final = np.array([r.get("coverage_final", np.nan) for r in rows], float)
    initial = np.array([r.get("coverage_initial", np.nan) for r in rows], float)
    ratios = sorted({k for r in rows for k in r if k.startswith("holdout_ratio_")})
    fig, axes = plt.subplots(1, 4 if ratios else 3, figsize=(20 if ratios else 15, 4))
    axes[0].plot(steps, final, ".", alpha=0.3, label="final coverage (episode)")
    if len(rows) >= 2:
        axes[0].plot(steps[len(steps) - len(_moving(final, window)):], _moving(final, window),
                     label=f"final, mean of {window}")
        axes[0].plot(steps[len(steps) - len(_moving(initial, window)):], _moving(initial, window),
                     "--", label=f"initial, mean of {window}")
    axes[0].set(xlabel="environment steps", ylabel="coverage", title="training episodes")
    axes[0].legend(fontsize=8)
    losses = sorted({k for r in rows for k in r if k.startswith("loss")})
    for key in losses:
        x = np.array([r["env_steps"] for r in rows if key in r], float)
        y = np.array([r[key] for r in rows if key in r], float)
        axes[1].plot(x, y, label=key, lw=1 if key != "loss" else 2)
    axes[1].set(xlabel="environment steps", ylabel="MSE", title="learner loss", yscale="log")
    if losses:
        axes[1].legend(fontsize=8)
    axes[2].plot(steps, [r.get("epsilon", np.nan) for r in rows])
    axes[2].set(xlabel="environment steps", ylabel="epsilon", title="exploration")
    for key in ratios:
        x = np.array([r["env_steps"] for r in rows if key in r], float)
        y = np.array([r[key] for r in rows if key in r], float)
        axes[3].plot(x, y, label=key.removeprefix("holdout_ratio_"))
    if ratios:
        axes[3].axhline(1.0, color="k", ls="--", lw=1, label="the mean predictor")
        axes[3].axhline(0.8, color="grey", ls=":", lw=1, label="20 % better")
        axes[3].set(xlabel="environment steps", ylabel="held-out MSE / the mean's",
                    title="held-out check per head")
        axes[3].legend(fontsize=8)
    return save_figure(fig, out)


def plot_comparison(runs: Mapping[str, Sequence[str | Path]], out: str | Path, *,
                    window: int = 40) -> Path:
    """Write the moving mean of each named run's training-episode final coverage as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, parts in runs.items():
        rows = [r for part in parts for r in read_log(part) if "coverage_final" in r]
        if len(rows) < 2:
            raise ValueError(f"{name}: fewer than two training episodes in {list(parts)}")
        steps = np.array([r["env_steps"] for r in rows], float)
        mean = _moving(np.array([r["coverage_final"] for r in rows], float), window)
        ax.plot(steps[len(steps) - len(mean):], mean, label=name)
    ax.set(xlabel="environment steps", ylabel=f"final coverage, mean of {window} episodes",
           title="training episodes (exploring)")
    ax.legend(fontsize=8)
    return save_figure(fig, out)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="RUN_DIR OUT.png, or with --compare NAME=RUN_DIR... OUT.png")
    parser.add_argument("--compare", action="store_true", help="one curve per NAME=RUN_DIR")
    parser.add_argument("--window", type=int, default=None, help="episodes in the moving mean")
    args = parser.parse_args(argv)
    *inputs, out = args.runs
    if args.compare:
        named = {item.partition("=")[0]: item.partition("=")[2].split(",") for item in inputs}
        print(plot_comparison(named, out, window=args.window or 40))
        return 0
    if len(inputs) != 1:
        parser.error("give RUN_DIR OUT.png (or --compare NAME=RUN_DIR ... OUT.png)")
    print(plot_training(inputs[0], out, window=args.window or 20))
    return 0


if __name__ == "__main__":
    sys.exit(main())
