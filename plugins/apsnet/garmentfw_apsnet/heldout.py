"""``python -m garmentfw_apsnet.heldout DATA...``: held-out value error of input variants.

Whether an input option helps (``coordinate_channels``), measured on recorded data instead of
on whole training runs: the transitions of the recorded runs ``DATA`` (``train.data``'s
loader, :func:`garmentfw.learning.load_offline`) are split by episode (every ``1/--holdout``-th
episode of each run held out), one cpu-preset learner per variant is trained for ``--updates``
Adam steps on batches of ``--batch`` drawn from the rest (the same draws for every variant),
and the mean squared error of each encoder's head on the held-out transitions is printed every
``--every`` updates, beside the error of predicting the training mean. Lower is better.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch

from garmentfw.learning import ReplayBuffer, load_offline
from garmentfw.learning.transitions import Transition, stack_transitions
from garmentfw.spatial import transform_set
from garmentfw_apsnet.configuration import APSNetConfig
from garmentfw_apsnet.learner import APSNetLearner

__all__ = ["heldout_errors", "main", "split_by_episode"]

VARIANTS = {"rgbd": False, "rgbd+coordinates": True}
"""Variant name -> its ``coordinate_channels``."""


def split_by_episode(runs: Sequence[Sequence[Transition]], holdout: int
                     ) -> tuple[list[Transition], list[Transition]]:
    """(train, held out): every ``holdout``-th episode of each run (in first-seen order) held out."""
    train: list[Transition] = []
    held: list[Transition] = []
    for transitions in runs:
        order: dict[str, int] = {}
        for t in transitions:
            index = order.setdefault(t.episode_id, len(order))
            (held if index % holdout == holdout - 1 else train).append(t)
    return train, held


@torch.no_grad()
def _errors(learner: APSNetLearner, held: Sequence[Transition], chunk: int = 64) -> np.ndarray:
    """(E,) mean squared error of each encoder's head on ``held``."""
    total = np.zeros(len(learner.encoders))
    for start in range(0, len(held), chunk):
        batch = stack_transitions(held[start:start + chunk])
        diff = learner.predictions(batch) - learner.targets(batch)
        total += (diff ** 2).sum(0).cpu().numpy()
    return total / len(held)


def heldout_errors(runs: Sequence[Sequence[Transition]], *, updates: int, batch_size: int,
                   every: int, holdout: int, seed: int) -> dict[str, Any]:
    """Held-out MSE per encoder after every ``every`` updates, for each of :data:`VARIANTS`."""
    train, held = split_by_episode(runs, holdout)
    if not train or not held:
        raise ValueError(f"{len(train)} training and {len(held)} held-out transitions: record more episodes")
    buffer = ReplayBuffer(len(train))
    buffer.extend(train)
    result: dict[str, Any] = {"train": len(train), "held_out": len(held), "variants": {}}
    baseline = APSNetLearner(APSNetConfig(preset="cpu"))
    mean = baseline.targets(stack_transitions(train)).mean(0)
    held_targets = torch.cat([baseline.targets(stack_transitions(held[i:i + 64]))
                              for i in range(0, len(held), 64)])
    result["encoders"] = list(baseline.encoders)
    result["predict_mean"] = ((held_targets - mean) ** 2).mean(0).tolist()
    for name, coordinates in VARIANTS.items():
        learner = APSNetLearner(APSNetConfig(preset="cpu", coordinate_channels=coordinates))
        rng = np.random.default_rng(seed)
        curve = []
        for update in range(1, updates + 1):
            learner.update(buffer.sample(batch_size, rng))
            if update % every == 0 or update == updates:
                learner.network.eval()
                curve.append({"updates": update, "mse": _errors(learner, held).tolist()})
                learner.network.train()
        result["variants"][name] = curve
    return result


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(prog="python -m garmentfw_apsnet.heldout", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("data", nargs="+", help="recorded runs (MCAP run directories)")
    parser.add_argument("--updates", type=int, default=800)
    parser.add_argument("--batch", type=int, default=32)
    parser.add_argument("--every", type=int, default=200)
    parser.add_argument("--holdout", type=int, default=5, help="hold out every N-th episode")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    transforms = transform_set("apsnet")
    runs = [load_offline([source], transforms).transitions for source in args.data]
    result = heldout_errors(runs, updates=args.updates, batch_size=args.batch, every=args.every,
                            holdout=max(2, args.holdout), seed=args.seed)
    if args.json:
        print(json.dumps(result))
        return 0
    heads = result["encoders"]
    print(f"{result['train']} training, {result['held_out']} held-out transitions; "
          f"held-out MSE per head ({', '.join(heads)})")
    print(f"{'predict the mean':24s}" + "".join(f"{v:10.5f}" for v in result["predict_mean"]))
    for name, curve in result["variants"].items():
        for point in curve:
            label = f"{name} @{point['updates']}"
            print(f"{label:24s}" + "".join(f"{v:10.5f}" for v in point["mse"]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
