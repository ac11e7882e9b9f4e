"""The value-map policy: weighted maps, masks, the best allowed primitive's argmax.

``act``: the observation under the K transforms, one pass of the network, each primitive's map
the weighted sum of its encoders' maps, the spatial action masks set invalid pixels to -inf,
the allowed primitive with the larger maximum wins and its argmax pixel and transform decode
to the action (:func:`garmentfw.spatial.select_action`; fling grasps snapped to the shoulders
when the method gives a ``shoulders`` function, APS-Net's Action Optimized Module). While exploring (training rollouts), with probability epsilon the
primitive is drawn at random among the allowed ones and the action uniformly among its valid
ones.

An action after which the observation did not change (the arms could not follow it, or the
grasp missed) is not chosen again for that observation: a greedy policy would otherwise repeat
it until the episode ends.
"""

from __future__ import annotations

import dataclasses
import hashlib
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from garmentfw.core import seeded_rng
from garmentfw.errors import ConfigError
from garmentfw.learning import EpsilonSchedule
from garmentfw.learning.heldout import rule_factors
from garmentfw.spatial import (
    AOM_THRESHOLD_PX,
    ActionMasks,
    observation_masks,
    sample_valid_action,
    select_action,
)
from garmentfw.timing import span
from garmentfw.types import Observation, PrimitiveAction, PrimitiveKind
from garmentfw.valuemaps.checkpoints import checkpoint_path
from garmentfw.valuemaps.config import ValueMapConfig
from garmentfw.valuemaps.inputs import ValueMapInputs
from garmentfw.valuemaps.network import load_weights, on_device
from garmentfw.valuemaps.runtime import OnnxNetwork, inference

__all__ = ["ValueMapPolicy", "checkpoint_path", "resolve_device"]


def resolve_device(name: str) -> torch.device:
    """``auto`` -> CUDA when available, else the CPU; ``cpu`` / ``cuda`` as named."""
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(name)


class ValueMapPolicy:
    """A value-map policy (:class:`garmentfw.core.Policy`); each method's policy is one.

    Args:
        config: The shared settings (transform set, allowed primitives, exploration, checkpoint).
        network: Images (K, C, H, W) -> maps (K, E, P, H, W); moved to the configured device.
        inputs: Builds the network input (its transform set is the policy's).
        weights: (E,) weight of each encoder's map in a primitive's value.
        decoders: The primitive of each of the P decoder indices.
        name: The policy's name, recorded in each action's ``info``.
        shipped: Folder of the plugin's shipped checkpoints (``policy.checkpoint=cpu``).
        shoulders: Observation -> (2, 2) shoulder keypoints (row, col) the fling grasps snap to
            when both are within ``aom_threshold_px``, or None (no AOM for that observation).
        aom_threshold_px: AOM ``delta``, pixels.
        encoders: Name of each of the E encoders (``e0``, ``e1``, ... when not given): a greedy
            action's ``info["map_spread"]`` holds, per encoder and for the weighted ``value``,
            the standard deviation of its maps over the valid pixels of the allowed primitives
            (the reward's unit): how much the map tells actions apart.

    """

    def __init__(self, config: ValueMapConfig, network: nn.Module, inputs: ValueMapInputs,
                 weights: Sequence[float], decoders: Sequence[PrimitiveKind], *, name: str,
                 shipped: Path | None = None,
                 shoulders: Callable[[Observation], np.ndarray | None] | None = None,
                 aom_threshold_px: float = AOM_THRESHOLD_PX,
                 encoders: Sequence[str] = ()) -> None:
        self.config, self.name = config, name
        self.encoders = tuple(encoders) or tuple(f"e{e}" for e in range(len(weights)))
        if len(self.encoders) != len(weights):
            raise ValueError(f"{len(self.encoders)} encoder names for {len(weights)} weights")
        self._shoulders, self._aom_threshold_px = shoulders, aom_threshold_px
        if config.threads:
            torch.set_num_threads(config.threads)
        self.device = resolve_device(config.device)
        self.inputs, self.transforms = inputs, inputs.transforms
        self.network = on_device(network, self.device).eval()
        self._infer: Callable[[torch.Tensor], torch.Tensor] | None = None  # made on first use
        self.decoders = tuple(decoders)
        self.allowed = tuple(kind for kind in config.allowed_kinds if kind in self.decoders)
        if not self.allowed:
            raise ConfigError(f"policy.primitives = {list(config.primitives)}: {name} has decoders "
                              f"for {[k.value for k in self.decoders]} only")
        self.schedule = EpsilonSchedule.of_policy(dataclasses.asdict(config))
        self.base_weights = tuple(float(w) for w in weights)
        """(E,) each encoder's weight as configured (``alpha``, ``beta``, ...)."""
        self.head_scales: dict[str, float] = {}
        """Encoder name -> factor of its map under ``config.calibrate_heads``; 1 when absent."""
        self._weights = torch.tensor(list(weights), dtype=torch.float32, device=self.device)
        self.env_steps = 0
        """Environment steps taken so far in training (sets epsilon); workers set it."""
        self._rng = seeded_rng(0)
        self._seen = b""
        self._tried: list[tuple[PrimitiveKind, tuple[int, int, int]]] = []
        if config.checkpoint:
            from garmentfw.learning import load_checkpoint

            folder = checkpoint_path(config.checkpoint, shipped)
            state = load_checkpoint(folder, load_buffer=False)
            load_weights(self.network, state.learner.weights, what=f"checkpoint {folder}")
            self.env_steps = int(state.config.get("env_steps", 0)) if state.config else 0
            self.set_head_scales(dict((state.config or {}).get("head_scales") or {}))

    def reset(self, *, seed: int) -> None:
        """Start an episode: its exploration draws derive from ``seed``."""
        self._rng = seeded_rng(seed)
        self._seen, self._tried = b"", []

    def load_weights(self, weights: Mapping[str, torch.Tensor]) -> None:
        """Load network weights (``state_dict`` names, with or without the ``value.`` prefix)."""
        load_weights(self.network, weights, what="these weights")
        if isinstance(self._infer, OnnxNetwork):
            self._infer.reload()

    def set_head_scales(self, scales: Mapping[str, Any]) -> None:
        """Weight each encoder's map by its factor under ``config.calibrate_heads`` too.

        ``scales``: rule -> encoder name -> factor, from the training run's held-out check
        (:func:`garmentfw.learning.heldout.factors_by_rule`; a checkpoint written before the
        rules holds the slope factors alone). A missing name keeps factor 1, and when every
        weighted factor is 0 (no map predicts anything yet) the configured weights stand alone.
        """
        self.head_scales = rule_factors(scales, self.config.calibrate_heads)
        effective = [w * self.head_scales.get(name, 1.0)
                     for name, w in zip(self.encoders, self.base_weights, strict=True)]
        if not any(effective):
            effective = list(self.base_weights)
        self._weights = torch.tensor(effective, dtype=torch.float32, device=self.device)

    def epsilon(self) -> float:
        """Current exploration rate (0 unless ``config.explore``)."""
        return self.schedule.value(self.env_steps) if self.config.explore else 0.0

    def masks(self, observation: Observation) -> ActionMasks:
        """Spatial action masks of the observation on this policy's transform set."""
        return observation_masks(self.transforms, observation,
                                 fling_assignments=self.config.fling_assignments)

    @torch.no_grad()
    def value_maps(self, observation: Observation) -> torch.Tensor:
        """(K, E, P, H, W) raw maps of every encoder and decoder (predicted reward changes).

        Evaluated by ``config.runtime`` (the ONNX export traces the network: no inference mode).
        """
        with span("inputs"):
            batch = self.inputs.decision_batch(observation, self.device)
        with span("network"):
            return self.evaluate(batch)

    @torch.no_grad()
    def evaluate(self, batch: torch.Tensor) -> torch.Tensor:
        """(K, C, H, W) network input -> (K, E, P, H, W) maps, by ``config.runtime``."""
        if self._infer is None:
            self._infer = inference(self.config.runtime, self.network, batch, self.device,
                                    self.config.threads or torch.get_num_threads())
        return self._infer(batch)

    def combine(self, raw: torch.Tensor) -> dict[PrimitiveKind, torch.Tensor]:
        """Allowed primitive -> (K, H, W) weighted value map from the raw (K, E, P, H, W) maps."""
        combined = torch.einsum("kephw,e->kphw", raw, self._weights)
        return {kind: combined[:, self.decoders.index(kind)] for kind in self.allowed}

    def map_spread(self, raw: torch.Tensor, combined: Mapping[PrimitiveKind, torch.Tensor],
                   masks: ActionMasks) -> dict[str, float]:
        """Encoder name and ``value`` -> standard deviation of its maps over the valid pixels.

        The pixels of every allowed primitive's map where its mask holds, pooled (the reward's
        unit; 0 without a valid pixel).
        """
        valid = {kind: torch.as_tensor(masks.for_kind(kind), device=raw.device) for kind in self.allowed}
        spread = {}
        for e, name in enumerate((*self.encoders, "value")):
            values = torch.cat([
                (combined[kind] if name == "value" else raw[:, e, self.decoders.index(kind)])[valid[kind]]
                for kind in self.allowed])
            spread[name] = float(values.double().std()) if values.numel() > 1 else 0.0
        return spread

    def shoulders_px(self, observation: Observation) -> np.ndarray | None:
        """(2, 2) shoulder keypoints (row, col) the fling grasps snap to, or None (no AOM)."""
        return self._shoulders(observation) if self._shoulders is not None else None

    def act(self, observation: Observation) -> PrimitiveAction:
        """The greedy action, or while exploring with probability epsilon a random valid one."""
        with span("masks"):
            masks = self._untried(observation)
        epsilon = self.epsilon()
        info: dict[str, Any] = {"policy": self.name, "epsilon": epsilon}
        if self.config.explore:
            self.env_steps += 1
        if self.config.explore and self._rng.random() < epsilon:
            # a random primitive (the other when it has no valid action)
            order = list(self.allowed) if self._rng.random() < 0.5 else list(reversed(self.allowed))
            with span("explore"):
                action = sample_valid_action(self.transforms, observation, masks, order,
                                             self._rng, info={**info, "explored": True})
        else:
            raw = self.value_maps(observation)
            with span("select"):
                combined = self.combine(raw)
                action = select_action(self.transforms, observation, combined,
                                       masks=masks, shoulders_px=self.shoulders_px(observation),
                                       aom_threshold_px=self._aom_threshold_px,
                                       info={**info, "explored": False,
                                             "map_spread": self.map_spread(raw, combined, masks)})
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
