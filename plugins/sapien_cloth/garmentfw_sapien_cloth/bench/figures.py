"""Redraw the simulator figures of docs/: ``python -m garmentfw_sapien_cloth.bench.figures OUT``.

Writes ``scene.png`` (the view camera with the arms holding a garment, and the observation's
RGB, depth, mask and reachability maps) and ``fling_before_after.png`` (a crumpled long sleeve
before and after one fling by its shoulders, the ``scripted`` expert's fling).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

__all__ = ["main"]


def _save(fig, path: Path) -> None:
    fig.savefig(path, dpi=110, bbox_inches="tight")


def main(argv: list[str] | None = None) -> int:
    """Write the figures into the given folder."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from garmentfw.metrics import coverage
    from garmentfw.policies import ScriptedPolicy
    from garmentfw.primitives import Fling, PickPlace
    from garmentfw.tasks import make_task
    from garmentfw.types import PrimitiveKind
    from garmentfw_sapien_cloth.simulator import SapienClothSimulator

    parser = argparse.ArgumentParser(prog="python -m garmentfw_sapien_cloth.bench.figures",
                                     description=__doc__.split("\n")[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--task", type=int, default=6, help="long-sleeve training task index")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    sim = SapienClothSimulator()
    task = make_task("long_sleeve", "train", args.task)
    before = sim.reset(task)
    policy = ScriptedPolicy()
    policy.reset(seed=task.seed)
    action = policy.act(before)
    while action.kind != PrimitiveKind.FLING:  # the expert's recentring comes first
        before = PickPlace().execute(sim, action).observation
        action = policy.act(before)
    view_before = sim.render_view()
    snapshots: list[np.ndarray] = []

    def grab(frame) -> None:
        if frame.gripper_positions["left"][2] > 0.65 and not snapshots:
            snapshots.append(sim.render_view())

    after = Fling().execute(sim, action, on_frame=grab).observation
    view_after = sim.render_view()
    assert before.target is not None  # this simulator always sets it
    area = before.target.flat_area_m2
    cov = [coverage(o.mask, o.camera, area) for o in (before, after)]

    fig, axes = plt.subplots(1, 6, figsize=(22, 4))
    axes[0].imshow(snapshots[0] if snapshots else view_after)
    axes[0].set_title("view camera: lifted for the fling")
    axes[1].imshow(before.rgb)
    axes[1].set_title("observation RGB (128x128)")
    depth = axes[2].imshow(before.depth, cmap="viridis")
    fig.colorbar(depth, ax=axes[2], fraction=0.046, label="depth, m")
    axes[2].set_title("depth")
    axes[3].imshow(before.mask, cmap="gray")
    axes[3].set_title("garment mask (segmentation)")
    for ax, arm in zip(axes[4:], ("left", "right"), strict=True):
        ax.imshow(sim.reachability_map(arm, height_m=0.03), cmap="gray")
        ax.set_title(f"{arm} arm reach at z = 3 cm")
    for ax in axes:
        ax.set_xticks([])
        ax.set_yticks([])
    _save(fig, args.out / "scene.png")
    plt.close(fig)

    fig, axes = plt.subplots(1, 4, figsize=(18, 4.5))
    axes[0].imshow(view_before)
    axes[0].set_title("before (view camera)")
    axes[1].imshow(before.rgb)
    axes[1].set_title(f"before: coverage {cov[0]:.2f}")
    axes[2].imshow(view_after)
    axes[2].set_title("after one shoulder fling (view camera)")
    axes[3].imshow(after.rgb)
    axes[3].set_title(f"after: coverage {cov[1]:.2f}")
    for ax in axes:
        ax.set_xticks([])
        ax.set_yticks([])
    _save(fig, args.out / "fling_before_after.png")
    plt.close(fig)
    sim.close()
    print(f"coverage before {cov[0]:.3f} after {cov[1]:.3f}; wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
