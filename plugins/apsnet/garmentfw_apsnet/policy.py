"""The APS-Net policy: value maps of every transform, masks, the primitive with the larger maximum.

One decision (``act``): the masked RGB-D observation under the 80 transforms, one pass of the
factorized network, each primitive's value map ``alpha V_C + beta V_I + (1 - alpha - beta) V_K``
(the enabled encoders' weights, :meth:`APSNetConfig.encoder_weights`), the spatial action masks
set invalid pixels to -inf, the primitive with the larger maximum wins and its argmax pixel and
transform decode to the action (:func:`garmentfw.spatial.select_action`), fling grasps snapped
to the shoulders by the AOM. While exploring (training rollouts), with probability epsilon the
primitive is drawn at random and the action uniformly among its valid ones.

An action after which the observation did not change (the arms could not follow it, or the
grasp missed) is not chosen again for that observation: a greedy policy would otherwise repeat
it until the episode ends.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import torch

from garmentfw.camera import world_to_pixel
from garmentfw.core import seeded_rng
from garmentfw.errors import ConfigError
from garmentfw.learning import EpsilonSchedule
from garmentfw.spatial import (
    ActionMasks,
    observation_masks,
    sample_valid_action,
    select_action,
    shoulder_keypoints,
    transform_set,
)
from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind
from garmentfw_apsnet.configuration import APSNetConfig
from garmentfw_apsnet.modeling import build_network, on_device
from garmentfw_apsnet.processor import APSNetProcessor

__all__ = ["SHIPPED", "APSNetPolicy", "checkpoint_path", "resolve_device"]

KIND_ORDER = (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)
"""Primitive of each decoder index of the network."""


SHIPPED = Path(__file__).resolve().parent / "checkpoints"
"""Checkpoints shipped with the package, by name (``policy.checkpoint=cpu``)."""


def checkpoint_path(name: str) -> Path:
    """A checkpoint folder: ``name`` itself when it exists, else a shipped checkpoint's.

    Raises:
        ConfigError: Neither exists.

    """
    path = Path(name).expanduser()
    if path.exists():
        return path
    if (SHIPPED / name).is_dir():
        return SHIPPED / name
    shipped = sorted(p.name for p in SHIPPED.iterdir() if p.is_dir()) if SHIPPED.is_dir() else []
    raise ConfigError(f"policy.checkpoint = {name!r} is neither a folder nor a shipped checkpoint "
                      f"(shipped: {', '.join(shipped) or 'none'}); give the checkpoint folder "
                      "garmentfw train wrote (<run_dir>/checkpoints/final)")


def resolve_device(name: str) -> torch.device:
    """``auto`` -> CUDA when available, else the CPU; ``cpu`` / ``cuda`` as named."""
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(name)


class APSNetPolicy:
    """APS-Net (:class:`garmentfw.core.Policy`); loads ``config.checkpoint`` when set."""

    def __init__(self, config: APSNetConfig | None = None) -> None:
        self.config = config or APSNetConfig()
        if self.config.threads:
            torch.set_num_threads(self.config.threads)
        self.device = resolve_device(self.config.device)
        self.transforms = transform_set(self.config.transforms)
        self.processor = APSNetProcessor(self.transforms,
                                         coordinate_channels=self.config.coordinate_channels)
        self.network = on_device(build_network(self.config), self.device)
        self.network.eval()
        self.schedule = EpsilonSchedule(start=self.config.epsilon_start,
                                        half_life_steps=self.config.epsilon_half_life_steps,
                                        floor=self.config.epsilon_floor)
        weights = torch.tensor([w for _, w in self.config.active_encoders()], dtype=torch.float32)
        self._weights = weights.to(self.device)
        self.env_steps = 0
        """Environment steps taken so far in training (sets epsilon); workers set it."""
        self._rng = seeded_rng(0)
        self._seen = b""
        self._tried: list[tuple[PrimitiveKind, tuple[int, int, int]]] = []
        if self.config.checkpoint:
            from garmentfw.learning import load_checkpoint

            state = load_checkpoint(checkpoint_path(self.config.checkpoint), load_buffer=False)
            self.load_weights(state.learner.weights)
            self.env_steps = int(state.config.get("env_steps", 0)) if state.config else 0

    def reset(self, *, seed: int) -> None:
        """Start an episode: its exploration draws derive from ``seed``."""
        self._rng = seeded_rng(seed)
        self._seen, self._tried = b"", []

    def load_weights(self, weights: Mapping[str, torch.Tensor]) -> None:
        """Load network weights (``state_dict`` names, with or without the ``value.`` prefix)."""
        plain = {k.removeprefix("value."): v for k, v in weights.items()}
        self.network.load_state_dict(plain)

    def epsilon(self) -> float:
        """Current exploration rate (0 unless ``config.explore``)."""
        return self.schedule.value(self.env_steps) if self.config.explore else 0.0

    def masks(self, observation: Observation) -> ActionMasks:
        """Spatial action masks of the observation on this policy's transform set."""
        return observation_masks(self.transforms, observation,
                                 fling_assignments=self.config.fling_assignments)

    @torch.inference_mode()
    def value_maps(self, observation: Observation) -> torch.Tensor:
        """(K, E, 2, H, W) raw maps of every enabled encoder and primitive (reward changes)."""
        batch = self.processor.decision_batch(observation, self.device)
        return self.network(batch)

    def combine(self, raw: torch.Tensor) -> dict[PrimitiveKind, torch.Tensor]:
        """Primitive -> (K, H, W) weighted value map from the raw (K, E, 2, H, W) maps."""
        combined = torch.einsum("kephw,e->kphw", raw, self._weights)
        return {kind: combined[:, i] for i, kind in enumerate(KIND_ORDER)}

    def shoulders_px(self, observation: Observation) -> np.ndarray | None:
        """(2, 2) shoulder keypoints (row, col) for the AOM, or None (no AOM, no keypoints)."""
        if not self.config.aom or observation.state is None:
            return None
        pixels = {name: world_to_pixel(observation.camera, np.asarray(point, np.float64))
                  for name, point in observation.state.keypoints.items()}
        return shoulder_keypoints(pixels)

    def act(self, observation: Observation) -> PrimitiveAction:
        """The greedy action, or while exploring with probability epsilon a random valid one."""
        action = self._decide(observation, self._untried(observation))
        index = action.info.get("transformed_pixel")
        if index is not None:
            self._tried.append((action.kind, (int(index[0]), int(index[1]), int(index[2]))))
        return action

    def _untried(self, observation: Observation) -> ActionMasks:
        """The masks without the actions already chosen for this same observation."""
        seen = hashlib.blake2b(np.ascontiguousarray(observation.rgb).tobytes()
                               + np.ascontiguousarray(observation.depth).tobytes(),
                               digest_size=16).digest()
        if seen != self._seen:
            self._seen, self._tried = seen, []
        masks = self.masks(observation)
        for kind, index in self._tried:
            masks = masks.excluding(kind, index)
        return masks

    def _decide(self, observation: Observation, masks: ActionMasks) -> PrimitiveAction:
        epsilon = self.epsilon()
        info: dict[str, Any] = {"policy": "apsnet", "epsilon": epsilon}
        if self.config.explore:
            self.env_steps += 1
            if self._rng.random() < epsilon:
                return self._explore(observation, masks, info)
        values = self.combine(self.value_maps(observation))
        return select_action(self.transforms, observation, values, masks=masks,
                             shoulders_px=self.shoulders_px(observation),
                             aom_threshold_px=self.config.aom_threshold_px,
                             info={**info, "explored": False})

    def _explore(self, observation: Observation, masks: ActionMasks,
                 info: dict[str, Any]) -> PrimitiveAction:
        """A random primitive (the other when it has no valid action), a uniform valid action."""
        order = list(KIND_ORDER) if self._rng.random() < 0.5 else list(reversed(KIND_ORDER))
        return sample_valid_action(self.transforms, observation, masks, order, self._rng,
                                   info={**info, "explored": True})
