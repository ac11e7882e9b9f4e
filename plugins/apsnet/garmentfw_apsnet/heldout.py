"""``python -m garmentfw_apsnet.heldout DATA... [--compare inputs|keypoint|target|goal|size]``: held-out value error of variants.

Whether an option helps the heads learn, measured on recorded data instead of on whole
training runs: the transitions of the recorded runs ``DATA`` (``train.data``'s loader,
:func:`garmentfw.learning.load_offline`) are split by episode (every ``1/--holdout``-th episode
of each run held out), one cpu-preset learner per variant is trained for ``--updates`` Adam
steps on batches of ``--batch`` drawn from the rest (the same draws for every variant), and the
mean squared error of each encoder's head on the held-out transitions is printed every
``--every`` updates, beside the error of predicting the training mean (per variant: the targets
may differ). Lower is better; what counts is each head's error relative to its mean's.

Variants: ``--compare inputs`` (:data:`VARIANTS`): masked RGB-D with and without coordinate
channels, the recorded rewards; ``--compare keypoint`` (:data:`KEYPOINT_VARIANTS`): the steps
re-scored with the keypoint term matched by name and by the garment's symmetry
(``CIKRewardConfig.keypoint_symmetry``); ``--compare target`` (:data:`TARGET_VARIANTS`): the
heads regress each term's change or its value after the action (``APSNetConfig.regress``);
``--compare goal`` (:data:`GOAL_VARIANTS`): the input without and with the goal pose's mask
(``APSNetConfig.target_channel``), the heads regressing what ``--regress`` says;
``--compare size --shares 0.125,0.25,0.5,1 [--goal]`` (:func:`size_errors`): one learner per share
of the training episodes, on the same held-out episodes (how a head's error falls with more
data), with the goal channel under ``--goal``.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch
from tqdm import tqdm

from garmentfw.learning import ReplayBuffer, load_offline
from garmentfw.learning.transitions import Transition, stack_transitions
from garmentfw.rewards import CIKReward, CIKRewardConfig
from garmentfw.spatial import transform_set
from garmentfw_apsnet.configuration import APSNetConfig
from garmentfw_apsnet.learner import APSNetLearner

__all__ = ["GOAL_VARIANTS", "KEYPOINT_VARIANTS", "TARGET_VARIANTS", "VARIANTS", "Variant", "heldout_errors", "input_variants", "main",
           "size_errors", "split_by_episode"]

Variant = tuple[Sequence[Sequence[Transition]], APSNetConfig]
"""A variant's recorded runs (their transitions, as scored) and the learner's config."""

VARIANTS = {"rgbd": False, "rgbd+coordinates": True}
"""Input variant name -> its ``coordinate_channels``."""
KEYPOINT_VARIANTS = {"keypoints by name": False, "keypoints by symmetry": True}
"""Keypoint variant name -> the reward's ``keypoint_symmetry``."""
TARGET_VARIANTS = {"regress delta": "delta", "regress after": "after"}
"""Target variant name -> ``APSNetConfig.regress``."""
GOAL_VARIANTS = {"rgbd": False, "rgbd+goal": True}
"""Goal variant name -> ``APSNetConfig.target_channel``."""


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


def input_variants(runs: Sequence[Sequence[Transition]]) -> dict[str, Variant]:
    """:data:`VARIANTS` on the same transitions."""
    return {name: (runs, APSNetConfig(preset="cpu", coordinate_channels=coordinates))
            for name, coordinates in VARIANTS.items()}


def heldout_errors(variants: dict[str, Variant], *, updates: int, batch_size: int,
                   every: int, holdout: int, seed: int) -> dict[str, Any]:
    """Held-out MSE per encoder after every ``every`` updates, and the mean's, for each variant."""
    result: dict[str, Any] = {"variants": {}, "predict_mean": {}}
    for name, (runs, config) in variants.items():
        train, held = split_by_episode(runs, holdout)
        _check_split(train, held)
        result.update(train=len(train), held_out=len(held))
        _fit(result, name, train, held, config, updates=updates, batch_size=batch_size, every=every,
             seed=seed)
    return result


def size_errors(runs: Sequence[Sequence[Transition]], shares: Sequence[float], config: APSNetConfig, *,
                updates: int, batch_size: int, every: int, holdout: int, seed: int) -> dict[str, Any]:
    """:func:`heldout_errors` of learners trained on the first ``share`` of the training episodes.

    The held-out episodes are the same for every share; the training episodes are taken in a
    seeded random order, so each share's episodes hold the smaller shares' (a learning curve in
    the amount of data: does a head's error fall as it sees more transitions?). Variant names
    are the training transition counts, e.g. ``"1210 transitions"``.
    """
    train, held = split_by_episode(runs, holdout)
    _check_split(train, held)
    episodes = list(dict.fromkeys(t.episode_id for t in train))
    order = [episodes[i] for i in np.random.default_rng(seed).permutation(len(episodes))]
    result: dict[str, Any] = {"variants": {}, "predict_mean": {}, "held_out": len(held), "train": {}}
    for share in shares:
        if not 0 < share <= 1:
            raise ValueError(f"a share of the training episodes is in (0, 1], not {share}")
        chosen = set(order[:max(1, round(share * len(order)))])
        subset = [t for t in train if t.episode_id in chosen]
        name = f"{len(subset)} transitions"
        result["train"][name] = len(subset)
        _fit(result, name, subset, held, config, updates=updates, batch_size=batch_size, every=every,
             seed=seed)
    return result


def _check_split(train: Sequence[Transition], held: Sequence[Transition]) -> None:
    if not train or not held:
        raise ValueError(f"{len(train)} training and {len(held)} held-out transitions: "
                         "record more episodes")


def _fit(result: dict[str, Any], name: str, train: Sequence[Transition], held: Sequence[Transition],
         config: APSNetConfig, *, updates: int, batch_size: int, every: int, seed: int) -> None:
    """Train one learner on ``train``; its held-out curve and the mean's error into ``result``."""
    buffer = ReplayBuffer(len(train))
    buffer.extend(train)
    torch.manual_seed(seed)
    learner = APSNetLearner(config)
    mean = learner.targets(stack_transitions(train)).mean(0)
    held_targets = torch.cat([learner.targets(stack_transitions(held[i:i + 64]))
                              for i in range(0, len(held), 64)])
    result["encoders"] = list(learner.encoders)
    result["predict_mean"][name] = ((held_targets - mean) ** 2).mean(0).tolist()
    rng = np.random.default_rng(seed)
    curve = []
    for update in tqdm(range(1, updates + 1), desc=name, unit="update", leave=False, disable=None):
        learner.update(buffer.sample(batch_size, rng))
        if update % every == 0 or update == updates:
            learner.network.eval()
            curve.append({"updates": update, "mse": _errors(learner, held).tolist()})
            learner.network.train()
    result["variants"][name] = curve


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
    parser.add_argument("--compare", choices=("inputs", "keypoint", "target", "goal", "size"),
                        default="inputs",
                        help="the variants: input channels, the keypoint term's matching, the regressed "
                             "target, the goal channel, or the share of the training episodes (--shares)")
    parser.add_argument("--shares", default="0.125,0.25,0.5,1",
                        help="--compare size: shares of the training episodes, comma separated")
    parser.add_argument("--regress", choices=("delta", "after"), default="delta",
                        help="--compare size and goal: what the heads regress (APSNetConfig.regress)")
    parser.add_argument("--goal", action="store_true",
                        help="--compare size: the input with the goal channel (APSNetConfig.target_channel)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    transforms = transform_set("apsnet")
    if args.compare == "size":
        runs = [load_offline([source], transforms, reward=CIKReward()).transitions for source in args.data]
        try:
            shares = [float(v) for v in args.shares.split(",")]
        except ValueError:
            parser.error(f"--shares takes numbers separated by commas, not {args.shares!r}")
        config = APSNetConfig(preset="cpu", regress=args.regress, target_channel=args.goal)
        result = size_errors(runs, shares, config,
                             updates=args.updates, batch_size=args.batch, every=args.every,
                             holdout=max(2, args.holdout), seed=args.seed)
        return _print(result, args.json)
    if args.compare == "inputs":
        variants = input_variants([load_offline([source], transforms).transitions
                                   for source in args.data])
    elif args.compare == "goal":
        runs = [load_offline([source], transforms, reward=CIKReward()).transitions
                for source in args.data]
        variants = {name: (runs, APSNetConfig(preset="cpu", regress=args.regress, target_channel=goal))
                    for name, goal in GOAL_VARIANTS.items()}
    elif args.compare == "target":
        runs = [load_offline([source], transforms, reward=CIKReward()).transitions
                for source in args.data]
        variants = {name: (runs, APSNetConfig(preset="cpu", regress=regress))
                    for name, regress in TARGET_VARIANTS.items()}
    else:
        variants = {}
        for name, symmetric in KEYPOINT_VARIANTS.items():
            reward = CIKReward(CIKRewardConfig(keypoint_symmetry=symmetric))
            runs = [load_offline([source], transforms, reward=reward).transitions
                    for source in args.data]
            variants[name] = (runs, APSNetConfig(preset="cpu"))
    result = heldout_errors(variants, updates=args.updates, batch_size=args.batch,
                            every=args.every, holdout=max(2, args.holdout), seed=args.seed)
    return _print(result, args.json)


def _print(result: dict[str, Any], as_json: bool) -> int:
    if as_json:
        print(json.dumps(result))
        return 0
    heads = result["encoders"]
    train = result["train"] if isinstance(result["train"], int) else "up to " + str(max(result["train"].values()))
    print(f"{train} training, {result['held_out']} held-out transitions; "
          f"held-out MSE per head ({', '.join(heads)})")
    for name, curve in result["variants"].items():
        mean = result["predict_mean"][name]
        print(f"{name + ': the mean':32s}" + "".join(f"{v:10.5f}" for v in mean))
        for point in curve:
            label = f"{name} @{point['updates']}"
            print(f"{label:32s}" + "".join(f"{v:10.5f}" for v in point["mse"])
                  + "   ratio " + " ".join(f"{v / m:.2f}" for v, m in zip(point["mse"], mean,
                                                                          strict=True)))
    return 0


if __name__ == "__main__":
    import sys

    from garmentfw.errors import GarmentfwError

    try:
        raise SystemExit(main())
    except (GarmentfwError, ValueError) as error:  # bad data or shares: one line, exit 2
        first = (str(error).splitlines() or [type(error).__name__])[0]
        print(f"python -m garmentfw_apsnet.heldout: error: {first}", file=sys.stderr)
        raise SystemExit(2) from None
