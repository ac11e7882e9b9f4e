"""Training curves of a ``garmentfw train`` run: ``python -m garmentfw.learning.plots RUN_DIR OUT.png``.

Three panels over environment steps, from ``train_log.jsonl``: the final coverage of each
training episode (dots) with its moving mean, the mean loss of each episode's updates (per
encoder when the learner reports them), and epsilon.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

__all__ = ["main", "plot_training", "read_log"]


def read_log(run_dir: str | Path) -> list[dict]:
    """The rows of a run's ``train_log.jsonl``."""
    path = Path(run_dir) / "train_log.jsonl"
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def _moving(values: np.ndarray, window: int) -> np.ndarray:
    kernel = np.ones(min(window, len(values))) / min(window, len(values))
    return np.convolve(values, kernel, mode="valid")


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
    fig, axes = plt.subplots(1, 3, figsize=(15, 4))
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
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run_dir")
    parser.add_argument("out")
    parser.add_argument("--window", type=int, default=20, help="episodes in the moving mean")
    args = parser.parse_args(argv)
    print(plot_training(args.run_dir, args.out, window=args.window))
    return 0


if __name__ == "__main__":
    sys.exit(main())
