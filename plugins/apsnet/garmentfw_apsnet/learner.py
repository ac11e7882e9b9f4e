"""APS-Net's learner: each encoder's head of the executed primitive regresses its reward change.

For a transition with primitive ``m``, transform ``k`` and transformed pixel ``(row, col)`` the
network sees the stored image under transform ``k`` and its maps are read at ``(row, col)`` of
decoder ``m``. ``per_encoder`` (the default): encoder ``e`` regresses its own term's change
(``delta_r_c``, ``delta_r_i``, ``delta_r_k``), MSE averaged over the batch and the encoders, so
each encoder learns what its name says and the weights ``alpha, beta`` only act at decision
time (the Table 3 grid and the ablations then change the decision, not what was learned).
``weighted``: the weighted value regresses ``delta_r_cik`` (with the enabled encoders' weights),
as Appendix A's loss writes it; the encoders are then free to split the sum any way.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import torch
import torch.nn.functional as F

from garmentfw.learning import KINDS, TERM_PREFIX, Batch, LearnerState
from garmentfw.spatial import transform_set
from garmentfw.types import PrimitiveKind
from garmentfw_apsnet.configuration import APSNetConfig
from garmentfw_apsnet.modeling import build_network, on_device
from garmentfw_apsnet.policy import KIND_ORDER, resolve_device
from garmentfw_apsnet.processor import APSNetProcessor, height_above_table

__all__ = ["TERMS", "APSNetLearner", "batch_images"]

TERMS = {"coverage": "delta_r_c", "iou": "delta_r_i", "keypoint": "delta_r_k"}
"""Encoder -> the reward term (of :class:`garmentfw.rewards.CIKReward`) it predicts."""


def batch_images(batch: Batch) -> np.ndarray:
    """(B, 4, H, W) network input (before the transform) of a batch of stored transitions."""
    out = [APSNetProcessor.images(rgb, height_above_table(intrinsics, pose, depth), mask)
           for rgb, depth, mask, intrinsics, pose in zip(
               batch["rgb"], batch["depth"], batch["mask"], batch["intrinsics"],
               batch["world_from_camera"], strict=True)]
    return np.stack(out)


class APSNetLearner:
    """Adam on the factorized network (:class:`garmentfw.learning.Learner`)."""

    def __init__(self, config: APSNetConfig | None = None) -> None:
        self.config = config or APSNetConfig()
        self.device = resolve_device(self.config.device)
        self.transforms = transform_set(self.config.transforms)
        """The transform set the policy acts on (:class:`garmentfw.learning.SpatialLearner`)."""
        self.processor = APSNetProcessor(self.transforms,
                                         coordinate_channels=self.config.coordinate_channels)
        self.network = on_device(build_network(self.config), self.device)
        self.network.train()
        self.optimizer = torch.optim.Adam(self.network.parameters(), lr=self.config.learning_rate)
        active = self.config.active_encoders()
        self.encoders = tuple(name for name, _ in active)
        self._weights = torch.tensor([w for _, w in active], dtype=torch.float32, device=self.device)
        self._decoder = {KINDS.index(kind): KIND_ORDER.index(kind)
                         for kind in (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)}

    def targets(self, batch: Batch) -> torch.Tensor:
        """(B, E) reward changes of the enabled encoders' terms."""
        columns = [batch[TERM_PREFIX + TERMS[name]] for name in self.encoders]
        return torch.as_tensor(np.stack(columns, 1), dtype=torch.float32, device=self.device)

    def predictions(self, batch: Batch) -> torch.Tensor:
        """(B, E) predicted changes at each transition's chosen pixel, transform and primitive."""
        inputs = self.processor.training_batch(batch_images(batch), batch["transform_index"],
                                               self.device)
        maps = self.network(inputs)  # (B, E, 2, H, W)
        index = torch.arange(maps.shape[0], device=self.device)
        unknown = sorted({int(k) for k in batch["kind"]} - set(self._decoder))
        if unknown:
            raise ValueError(f"APS-Net learns fling and pick-and-place only; the batch holds "
                             f"{[KINDS[k].value for k in unknown]} transitions")
        decoder = torch.as_tensor([self._decoder[int(k)] for k in batch["kind"]], device=self.device)
        pixel = torch.as_tensor(np.asarray(batch["pixel"], np.int64), device=self.device)
        return maps[index, :, decoder, pixel[:, 0], pixel[:, 1]]

    def update(self, batch: Batch) -> Mapping[str, float]:
        """One Adam step; returns ``loss`` and the per-encoder MSE (``loss_<encoder>``)."""
        predicted, target = self.predictions(batch), self.targets(batch)
        per_encoder = ((predicted - target) ** 2).mean(0)
        if self.config.target == "weighted":
            loss = F.mse_loss(predicted @ self._weights, target @ self._weights)
        else:
            loss = per_encoder.mean()
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.optimizer.step()
        losses = {"loss": float(loss.detach())}
        losses.update({f"loss_{name}": float(v) for name, v in zip(self.encoders, per_encoder.detach(),
                                                                    strict=True)})
        return losses

    def state(self) -> LearnerState:
        """Weights (``value.`` prefix) and the Adam state."""
        return LearnerState(weights={f"value.{k}": v for k, v in self.network.state_dict().items()},
                            optimizer=self.optimizer.state_dict())

    def load_state(self, state: LearnerState) -> None:
        """Continue from ``state``."""
        self.network.load_state_dict({k.removeprefix("value."): v for k, v in state.weights.items()})
        self.optimizer.load_state_dict(dict(state.optimizer))

    def policy_weights(self) -> Mapping[str, torch.Tensor]:
        """CPU copies of the network weights for the rollout workers' policies."""
        return {f"value.{k}": v.detach().cpu().clone() for k, v in self.network.state_dict().items()}
