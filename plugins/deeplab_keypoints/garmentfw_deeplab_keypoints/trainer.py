"""Training steps of the keypoint network: augmented images, Gaussian targets, per-pixel BCE.

Each sample is rotated and scaled (:mod:`.augmentation`, the labels moved with the image), its
labels become Gaussian heatmaps (:mod:`.heatmaps`), and the loss is the mean over pixels,
keypoints and the batch of the binary cross-entropy between the sigmoid of the logits and the
targets (the paper's), minimised by Adam.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import torch
import torch.nn.functional as F

from garmentfw.learning import LearnerState
from garmentfw.types import GarmentCategory
from garmentfw.valuemaps import resolve_device
from garmentfw_deeplab_keypoints.augmentation import augment
from garmentfw_deeplab_keypoints.configuration import KEYPOINTS, DeepLabKeypointsConfig
from garmentfw_deeplab_keypoints.heatmaps import gaussian_heatmaps
from garmentfw_deeplab_keypoints.modeling import build_network

__all__ = ["KeypointTrainer"]


class KeypointTrainer:
    """One category's network and its Adam optimizer.

    Args:
        config: Preset, sigma, augmentation ranges, learning rate, device.
        category: The garment category (its keypoints are the output channels).

    """

    def __init__(self, config: DeepLabKeypointsConfig, category: GarmentCategory) -> None:
        self.config, self.category = config, category
        self.names = KEYPOINTS[category]
        self.device = resolve_device(config.device)
        self.network = build_network(config, len(self.names)).to(self.device)
        self.optimizer = torch.optim.Adam(self.network.parameters(), lr=config.learning_rate)

    def learning_rate(self, epoch: int) -> float:
        """The learning rate of 0-based ``epoch``: a tenth less at every drop it has passed."""
        drops = sum(1 for e in self.config.learning_rate_drops if epoch >= int(e))
        return self.config.learning_rate * 0.1**drops

    def start_epoch(self, epoch: int) -> None:
        """Set Adam's learning rate for 0-based ``epoch`` (after a resume too)."""
        for group in self.optimizer.param_groups:
            group["lr"] = self.learning_rate(epoch)

    def batch(self, images: np.ndarray, keypoints_px: np.ndarray, rng: np.random.Generator | None
              ) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, 3, H, W) inputs and (B, K, H, W) targets; augmented when ``rng`` is given."""
        inputs, targets = [], []
        low, high = self.config.scale_range
        for image, labels in zip(images, keypoints_px, strict=True):
            if rng is not None:
                image, labels = augment(image, labels,
                                        float(rng.uniform(-1, 1) * self.config.max_rotation_rad),
                                        float(rng.uniform(low, high)))
            inputs.append(np.asarray(image, np.float32).transpose(2, 0, 1) / 255.0)
            targets.append(gaussian_heatmaps(labels, image.shape[:2], self.config.sigma_px))
        return (torch.as_tensor(np.stack(inputs), device=self.device),
                torch.as_tensor(np.stack(targets), device=self.device))

    def loss(self, inputs: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
        """Mean per-pixel binary cross-entropy of the heatmap logits."""
        return F.binary_cross_entropy_with_logits(self.network(inputs), targets)

    def update(self, images: np.ndarray, keypoints_px: np.ndarray,
               rng: np.random.Generator | None) -> Mapping[str, float]:
        """One Adam step on (B, H, W, 3) uint8 images and their (B, K, 2) labels (row, col)."""
        self.network.train()
        loss = self.loss(*self.batch(images, keypoints_px, rng))
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.optimizer.step()
        return {"loss": float(loss.detach())}

    @torch.no_grad()
    def calibrate(self, images: np.ndarray, batch: int = 32) -> None:
        """Re-estimate every BatchNorm's statistics on (N, H, W, 3) uint8 images (precise BN).

        The running averages kept during training lag the weights (MobileNetV3's momentum is
        0.01) and see augmented batches; left as they are, eval-mode maps came out nearly flat
        (held-out error 69 px against 18 px in train mode after 40 epochs). This pass replaces
        them with the plain average over ``images`` at the current weights, dropout off.
        """
        norms = [m for m in self.network.modules() if isinstance(m, torch.nn.modules.batchnorm._BatchNorm)]
        momenta = [m.momentum for m in norms]
        self.network.eval()
        for norm in norms:
            norm.reset_running_stats()
            norm.momentum = None  # cumulative average over the pass
            norm.train()
        for start in range(0, len(images), batch):
            chunk = np.asarray(images[start:start + batch], np.float32).transpose(0, 3, 1, 2)
            self.network(torch.as_tensor(chunk / 255.0, device=self.device))
        for norm, momentum in zip(norms, momenta, strict=True):
            norm.momentum = momentum
        self.network.eval()

    def state(self) -> LearnerState:
        """The network's weights and Adam's state (for checkpoints)."""
        return LearnerState(weights=self.network.state_dict(), optimizer=self.optimizer.state_dict())

    def load_state(self, state: LearnerState) -> None:
        """Continue from a saved state: weights and, when saved, Adam's moments."""
        self.network.load_state_dict(dict(state.weights))
        if state.optimizer:
            self.optimizer.load_state_dict(dict(state.optimizer))

    @torch.inference_mode()
    def heatmaps(self, images: np.ndarray) -> np.ndarray:
        """(B, K, H, W) predicted maps (0-1) of (B, H, W, 3) uint8 images."""
        self.network.eval()
        inputs = torch.as_tensor(np.asarray(images, np.float32).transpose(0, 3, 1, 2) / 255.0,
                                 device=self.device)
        return torch.sigmoid(self.network(inputs)).cpu().numpy()
