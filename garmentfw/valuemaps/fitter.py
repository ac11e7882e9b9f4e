"""The learner step of a value-map policy: the executed primitive's maps regress the reward terms.

For a transition with primitive ``m``, transform ``k`` and transformed pixel ``(row, col)`` the
network sees the stored image under transform ``k`` and its maps are read at ``(row, col)`` of
decoder ``m``. ``per_encoder``: encoder ``e`` regresses its own reward term (MSE averaged over
the batch and the encoders), so each encoder learns what its name says and the encoder
weights only act at decision time. ``weighted``: the weighted value regresses the weighted sum
of the terms; the encoders are then free to split it any way.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from garmentfw.errors import ConfigError
from garmentfw.learning import KINDS, TERM_PREFIX, Batch, LearnerState
from garmentfw.timing import span
from garmentfw.types import PrimitiveKind
from garmentfw.valuemaps.config import Target, ValueMapConfig
from garmentfw.valuemaps.inputs import ValueMapInputs
from garmentfw.valuemaps.network import load_weights, on_device
from garmentfw.valuemaps.policy import resolve_device

__all__ = ["ValueMapFitter"]


class ValueMapFitter:
    """Adam on a value-map network (the core of each method's :class:`garmentfw.learning.Learner`).

    Args:
        config: The shared settings (learning rate, device, allowed primitives).
        network: Images (B, C, H, W) -> maps (B, E, P, H, W); moved to the configured device.
        inputs: Builds the network input of stored transitions.
        encoders: (encoder name, reward term it regresses, weight) for each of the E encoders;
            the term is a key of :attr:`garmentfw.types.StepRecord.reward_terms`.
        decoders: The primitive of each of the P decoder indices.
        target: :class:`~garmentfw.valuemaps.config.Target` (or its value).

    """

    def __init__(self, config: ValueMapConfig, network: nn.Module, inputs: ValueMapInputs,
                 encoders: Sequence[tuple[str, str, float]], decoders: Sequence[PrimitiveKind], *,
                 target: Target | str = Target.PER_ENCODER) -> None:
        try:
            target = Target[str(target)]
        except KeyError:
            raise ValueError(f"target {target!r} is not one of {', '.join(Target)}") from None
        self.device = resolve_device(config.device)
        self.inputs, self.transforms = inputs, inputs.transforms
        self.network = on_device(network, self.device)
        self.network.train()
        self.optimizer = torch.optim.Adam(self.network.parameters(), lr=config.learning_rate)
        self.encoders = tuple(name for name, _, _ in encoders)
        self.terms = tuple(term for _, term, _ in encoders)
        self.target = target
        self._weights = torch.tensor([w for _, _, w in encoders], dtype=torch.float32,
                                     device=self.device)
        self.kinds = tuple(kind for kind in config.allowed_kinds if kind in decoders)
        """The primitives the policy chooses: recorded transitions of others are not trained on."""
        self._decoder = {KINDS.index(kind): list(decoders).index(kind) for kind in decoders}

    def targets(self, batch: Batch) -> torch.Tensor:
        """(B, E) the reward terms each encoder regresses.

        Raises:
            ConfigError: The batch has no such term (another reward scored it).

        """
        self._check_terms(batch)
        columns = [batch[TERM_PREFIX + term] for term in self.terms]
        return torch.as_tensor(np.stack(columns, 1), dtype=torch.float32, device=self.device)

    def predictions(self, batch: Batch) -> torch.Tensor:
        """(B, E) predicted terms at each transition's chosen pixel, transform and primitive."""
        unknown = sorted({int(k) for k in batch["kind"]} - set(self._decoder))
        if unknown:
            raise ValueError(f"this network has decoders for {[KINDS[k].value for k in self._decoder]}"
                             f" only; the batch holds {[KINDS[k].value for k in unknown]} transitions")
        with span("inputs"):
            inputs = self.inputs.training_batch(self.inputs.batch_images(batch),
                                                batch["transform_index"], self.device)
        with span("forward"):
            maps = self.network(inputs)  # (B, E, P, H, W)
        index = torch.arange(maps.shape[0], device=self.device)
        decoder = torch.as_tensor([self._decoder[int(k)] for k in batch["kind"]], device=self.device)
        pixel = torch.as_tensor(np.asarray(batch["pixel"], np.int64), device=self.device)
        return maps[index, :, decoder, pixel[:, 0], pixel[:, 1]]

    def _check_terms(self, batch: Batch) -> None:
        missing = [t for t in self.terms if TERM_PREFIX + t not in batch]
        if missing:
            have = sorted(k.removeprefix(TERM_PREFIX) for k in batch if k.startswith(TERM_PREFIX))
            raise ConfigError(f"the learner regresses {missing}, which the transitions' reward does "
                              f"not give (it gives {have}); choose the reward that makes them "
                              "(reward=cik, coverage or funnels)")

    def head_targets(self, batch: Batch) -> dict[str, np.ndarray]:
        """Encoder name (and ``value``, the weighted sum, with several) -> (B,) its regressed term.

        Reads only the batch's reward-term columns (:class:`garmentfw.learning.CheckedLearner`).
        """
        self._check_terms(batch)
        columns = np.stack([np.asarray(batch[TERM_PREFIX + t], np.float64) for t in self.terms], 1)
        return self._heads(columns)

    @torch.no_grad()
    def head_predictions(self, batch: Batch) -> dict[str, np.ndarray]:
        """Encoder name (and ``value``) -> (B,) prediction at each transition's chosen pixel."""
        return self._heads(self.predictions(batch).double().cpu().numpy())

    def _heads(self, columns: np.ndarray) -> dict[str, np.ndarray]:
        heads = {name: columns[:, e] for e, name in enumerate(self.encoders)}
        if len(self.encoders) > 1:
            heads["value"] = columns @ self._weights.double().cpu().numpy()
        return heads

    def update(self, batch: Batch) -> Mapping[str, float]:
        """One Adam step; returns ``loss`` and the per-encoder MSE (``loss_<encoder>``)."""
        predicted, target = self.predictions(batch), self.targets(batch)
        per_encoder = ((predicted - target) ** 2).mean(0)
        if self.target is Target.WEIGHTED:
            loss = F.mse_loss(predicted @ self._weights, target @ self._weights)
        else:
            loss = per_encoder.mean()
        with span("backward"):
            self.optimizer.zero_grad(set_to_none=True)
            loss.backward()
            self.optimizer.step()
        losses = {"loss": float(loss.detach())}
        if len(self.encoders) > 1:
            losses.update({f"loss_{name}": float(v)
                           for name, v in zip(self.encoders, per_encoder.detach(), strict=True)})
        return losses

    def state(self) -> LearnerState:
        """Weights (``value.`` prefix) and the Adam state."""
        return LearnerState(weights={f"value.{k}": v for k, v in self.network.state_dict().items()},
                            optimizer=self.optimizer.state_dict())

    def load_state(self, state: LearnerState) -> None:
        """Continue from ``state``."""
        load_weights(self.network, state.weights, what="the saved learner state")
        self.optimizer.load_state_dict(dict(state.optimizer))

    def policy_weights(self) -> Mapping[str, torch.Tensor]:
        """CPU copies of the network weights for the rollout workers' policies."""
        return {f"value.{k}": v.detach().cpu().clone() for k, v in self.network.state_dict().items()}
