"""``python -m garmentfw.learning.visibility DATA... [--terms ...] [--given ...]``: which reward terms the camera shows.

A head can learn a reward term only as far as the observation determines it. This check asks
the question without the dynamics in the way: it regresses terms of the state *in* an
observation (the ``_before`` forms: ``r_k_before`` is the keypoint term of the pile the camera
sees) from that observation alone.

- **Data**: the ``before`` observations of the recorded runs ``DATA`` with their recorded
  terms (:func:`garmentfw.learning.load_offline`, no re-scoring); every ``--holdout``-th
  episode held out, so that no held-out image shares an episode with a training one.
- **Input**: the masked colour image (3 channels, 0-1), the garment mask, the depth minus its
  median under the mask (metres) and, where recorded, the goal pose's mask; average-pooled to
  ``--size`` pixels a side. With ``--action SET`` (the transform set the actions were chosen
  on) also the step's action: a Gaussian of one pooled pixel at each of its two points (the
  fling's grasps, or the pick and the place) and a plane that is 1 for a fling; then the
  terms to ask for are the step's changes (``delta_r_k``), which depend on the action.
- **Regressor** (:class:`ImageRegressor`): four stride-2 convolutions, the features' mean and
  maximum over the image, one linear layer; one output per term, each standardized by its
  training mean and spread. Trained with Adam on batches of ``--batch``, each image turned by
  a random rotation by a multiple of 90 degrees and a random mirror (with the goal mask
  turned alike: coverage, IoU against the goal and the mirror-aware keypoint distance do not
  change under a motion of both).
- **Baseline**: a least-squares line (with intercept) of each term on the ``--given`` terms,
  fitted on the training split; with the default ``r_c_before r_i_before`` it is what coverage
  and IoU, both read off the mask, say about a term.

Printed per term: the held-out MSE of the regressor (best over its checks, and the last) and
of the baseline, each as a ratio of the training mean's MSE on the held-out images. A ratio
near 1 means the image says nothing about the term; a regressor no better than the baseline
means it says nothing beyond the given terms.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from torch import nn
from tqdm import tqdm

from garmentfw.errors import ConfigError, GarmentfwError
from garmentfw.learning.transitions import Transition
from garmentfw.spatial import TransformSet, action_offsets_px
from garmentfw.types import PrimitiveKind

__all__ = ["DEFAULT_GIVEN", "DEFAULT_TERMS", "ImageRegressor", "VisibilityData", "action_channels",
           "image_inputs", "linear_ratios", "main", "visibility"]

DEFAULT_TERMS = ("r_c_before", "r_i_before", "r_k_before")
"""The terms regressed by default: coverage, IoU and the keypoint term of the pile seen."""
DEFAULT_GIVEN = ("r_c_before", "r_i_before")
"""The baseline's inputs by default: the terms the garment mask determines."""


@dataclass(frozen=True)
class VisibilityData:
    """Inputs and targets of one split."""

    images: np.ndarray
    """(N, C, S, S) float32 network inputs (:func:`image_inputs`)."""
    targets: np.ndarray
    """(N, T) float64 recorded terms, in the order of the terms asked for."""
    given: np.ndarray
    """(N, G) float64 the baseline's input terms."""


def action_channels(transition: Transition, transforms: TransformSet, size: int) -> np.ndarray:
    """(3, size, size) float32 channels of the step's action in the pooled observation frame.

    A unit Gaussian (sigma one pixel) at each of the action's two points, and a plane of 1 for
    a fling (0 otherwise).
    """
    points = transforms.to_original(transition.transform_index, np.asarray(transition.pixel, float)
                                    + action_offsets_px(transforms, transition.kind))
    points = (points + 0.5) * size / transition.mask.shape[0] - 0.5
    rows, cols = np.mgrid[0:size, 0:size]
    blobs = [np.exp(-((rows - r) ** 2 + (cols - c) ** 2) / 2.0) for r, c in points]
    fling = np.full((size, size), float(transition.kind is PrimitiveKind.FLING))
    return np.stack([*blobs, fling]).astype(np.float32)


def image_inputs(transitions: Sequence[Transition], size: int, *,
                 transforms: TransformSet | None = None) -> np.ndarray:
    """(N, C, size, size) float32: masked RGB, mask, depth minus its masked median (m), goal mask.

    The goal channel is present when every transition records a goal mask; with ``transforms``
    the :func:`action_channels` follow. The images are average-pooled by an integer factor, so
    ``size`` must divide their side.
    """
    first = transitions[0].mask.shape
    if first[0] != first[1] or first[0] % size:
        raise ConfigError(f"--size {size} must divide the square images' side {first[0]} "
                          f"(try {first[0] // 2} or {first[0] // 4})")
    goal = all(t.target_mask is not None for t in transitions)
    factor = first[0] // size
    rows = []
    for t in transitions:
        mask = t.mask.astype(np.float32)
        depth = t.depth - (np.median(t.depth[t.mask]) if t.mask.any() else 0.0)
        channels = [*(t.rgb.astype(np.float32).transpose(2, 0, 1) / 255.0 * mask),
                    mask, np.where(t.mask, depth, 0.0).astype(np.float32)]
        if goal:
            channels.append(np.asarray(t.target_mask, dtype=np.float32))
        stack = np.stack(channels)
        pooled = stack.reshape(len(channels), size, factor, size, factor).mean((2, 4))
        if transforms is not None:
            pooled = np.concatenate([pooled, action_channels(t, transforms, size)])
        rows.append(pooled)
    return np.stack(rows).astype(np.float32)


def _split(transitions: Sequence[Transition], holdout: int) -> tuple[list[Transition], list[Transition]]:
    """(train, held out): every ``holdout``-th episode (in first-seen order) held out."""
    order: dict[str, int] = {}
    train: list[Transition] = []
    held: list[Transition] = []
    for t in transitions:
        index = order.setdefault(t.episode_id, len(order))
        (held if index % holdout == holdout - 1 else train).append(t)
    return train, held


def _terms(transitions: Sequence[Transition], names: Sequence[str]) -> np.ndarray:
    """(N, len(names)) the recorded terms, or a one-line error naming a missing one."""
    known = transitions[0].reward_terms
    missing = [n for n in names if n not in known]
    if missing:
        raise ConfigError(f"the recorded steps have no term {missing[0]!r}; "
                          f"known terms: {', '.join(sorted(known))}")
    return np.array([[t.reward_terms[n] for n in names] for t in transitions], dtype=np.float64)


def _data(transitions: Sequence[Transition], terms: Sequence[str], given: Sequence[str],
          size: int, transforms: TransformSet | None) -> VisibilityData:
    targets, inputs = _terms(transitions, terms), _terms(transitions, given)
    return VisibilityData(image_inputs(transitions, size, transforms=transforms), targets, inputs)


class ImageRegressor(nn.Module):
    """Four stride-2 3x3 convolutions (ReLU), mean and max pooled, one linear layer."""

    def __init__(self, channels: int, outputs: int, *, width: int = 32) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        previous = channels
        for out in (width, width, 2 * width, 2 * width):
            layers += [nn.Conv2d(previous, out, 3, stride=2, padding=1), nn.ReLU()]
            previous = out
        self.features = nn.Sequential(*layers)
        self.head = nn.Linear(2 * previous, outputs)

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        """(B, C, S, S) -> (B, outputs)."""
        features = self.features(images)
        return self.head(torch.cat([features.mean((2, 3)), features.amax((2, 3))], dim=1))


def _turn(images: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Each image turned by a random multiple of 90 degrees, then mirrored at random."""
    out = np.empty_like(images)
    for i, image in enumerate(images):
        turned = np.rot90(image, k=int(rng.integers(4)), axes=(1, 2))
        out[i] = turned[:, :, ::-1] if rng.random() < 0.5 else turned
    return out


def linear_ratios(train: VisibilityData, held: VisibilityData) -> np.ndarray:
    """(T,) held-out MSE of a least-squares line on the given terms / the training mean's."""
    design = np.column_stack([train.given, np.ones(len(train.given))])
    coef, *_ = np.linalg.lstsq(design, train.targets, rcond=None)
    predicted = np.column_stack([held.given, np.ones(len(held.given))]) @ coef
    return _mse(predicted, held.targets) / _mse(train.targets.mean(0), held.targets)


def _mse(predicted: np.ndarray, targets: np.ndarray) -> np.ndarray:
    return np.asarray(((predicted - targets) ** 2).mean(0), dtype=np.float64)


def visibility(transitions: Sequence[Transition], *, terms: Sequence[str] = DEFAULT_TERMS,
               given: Sequence[str] = DEFAULT_GIVEN, size: int = 64, holdout: int = 5,
               updates: int = 1500, batch_size: int = 64, every: int = 250,
               learning_rate: float = 1e-3, seed: int = 0,
               transforms: TransformSet | None = None) -> dict[str, Any]:
    """Held-out errors of the image regressor and of the baseline, per term (see the module).

    With ``transforms`` (the set the actions were chosen on) the regressor also sees the action.

    Raises:
        ConfigError: No updates, too few episodes to hold any out, or a term the steps do not
            record.

    """
    if min(updates, every, batch_size) < 1:
        raise ConfigError(f"--updates, --every and --batch must be at least 1, got {updates}, "
                          f"{every} and {batch_size}")
    train_t, held_t = _split(transitions, max(2, holdout))
    if not train_t or not held_t:
        raise ConfigError(f"{len(transitions)} transitions give no held-out episode at --holdout "
                          f"{holdout}; record more episodes or lower --holdout")
    train, held = (_data(part, terms, given, size, transforms) for part in (train_t, held_t))
    mean, spread = train.targets.mean(0), train.targets.std(0) + 1e-9
    mean_mse = _mse(mean, held.targets)
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    network = ImageRegressor(train.images.shape[1], len(terms))
    optimizer = torch.optim.Adam(network.parameters(), lr=learning_rate)
    standardized = torch.as_tensor((train.targets - mean) / spread, dtype=torch.float32)
    curve = []
    for update in tqdm(range(1, updates + 1), desc="visibility", unit="update", disable=None):
        chosen = rng.integers(len(train.images), size=batch_size)
        images = torch.from_numpy(_turn(train.images[chosen], rng))
        loss = ((network(images) - standardized[chosen]) ** 2).mean()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        if update % every == 0 or update == updates:
            with torch.no_grad():
                network.eval()
                out = torch.cat([network(torch.from_numpy(held.images[i:i + 256]))
                                 for i in range(0, len(held.images), 256)]).numpy()
                network.train()
            curve.append({"updates": update,
                          "ratio": (_mse(out * spread + mean, held.targets) / mean_mse).tolist()})
    ratios = np.array([c["ratio"] for c in curve])
    return {"terms": list(terms), "given": list(given), "train": len(train_t), "held_out": len(held_t),
            "goal_channel": all(t.target_mask is not None for t in transitions),
            "action": transforms is not None, "size": size, "updates": updates,
            "mean_mse": mean_mse.tolist(), "curve": curve,
            "best_ratio": ratios.min(0).tolist(), "last_ratio": ratios[-1].tolist(),
            "baseline_ratio": linear_ratios(train, held).tolist()}


def _table(result: dict[str, Any]) -> str:
    lines = [f"{result['train']} training and {result['held_out']} held-out observations, "
             f"{result['updates']} updates, {result['size']} px, goal channel "
             f"{'on' if result['goal_channel'] else 'off'}, action {'on' if result['action'] else 'off'}; "
             "held-out MSE / the training mean's",
             "", f"| term | image, best | image, last | line on {', '.join(result['given'])} | mean's MSE |",
             "|---|---|---|---|---|"]
    for i, term in enumerate(result["terms"]):
        lines.append(f"| {term} | {result['best_ratio'][i]:.2f} | {result['last_ratio'][i]:.2f} | "
                     f"{result['baseline_ratio'][i]:.2f} | {result['mean_mse'][i]:.4f} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    from garmentfw.learning.offline import load_offline
    from garmentfw.spatial import transform_set

    parser = argparse.ArgumentParser(prog="python -m garmentfw.learning.visibility", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("data", nargs="+", help="recorded runs (MCAP run directories)")
    parser.add_argument("--terms", default=",".join(DEFAULT_TERMS), help="terms to regress, comma separated")
    parser.add_argument("--given", default=",".join(DEFAULT_GIVEN),
                        help="the baseline line's input terms, comma separated")
    parser.add_argument("--size", type=int, default=64, help="input side after pooling, pixels")
    parser.add_argument("--holdout", type=int, default=5, help="hold out every N-th episode")
    parser.add_argument("--updates", type=int, default=1500)
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--every", type=int, default=250)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--action", metavar="SET", default=None,
                        help="also show the action, decoded on this transform set (apsnet, flingbot, ...)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    try:
        transforms = transform_set(args.action) if args.action else None
        transitions = load_offline(args.data, transforms).transitions
        result = visibility(transitions, terms=[t for t in args.terms.split(",") if t],
                            given=[g for g in args.given.split(",") if g],
                            size=args.size, holdout=args.holdout, updates=args.updates,
                            batch_size=args.batch, every=args.every, seed=args.seed,
                            transforms=transforms)
    except GarmentfwError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2) if args.json else _table(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
