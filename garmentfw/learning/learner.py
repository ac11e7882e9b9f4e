"""The learner: what a training loop drives, checkpoints and pushes to rollout workers.

A learner owns its networks and optimizers; the training loop gives it batches from the
replay buffer (:data:`~garmentfw.learning.transitions.Batch`), saves its :class:`LearnerState`
in checkpoints (:func:`~garmentfw.learning.checkpoint.save_checkpoint`) and sends its
:meth:`Learner.policy_weights` to the rollout workers, whose policy (a plain
:class:`garmentfw.core.Policy`) loads them. Learners are registered with
``garmentfw_register_learners`` (:class:`garmentfw.registry.ComponentKind` ``LEARNER``) and
selected with ``learner=<name>``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    import numpy as np
    import torch

    from garmentfw.learning.transitions import Batch
    from garmentfw.spatial import TransformSet
    from garmentfw.types import PrimitiveKind

__all__ = ["CheckedLearner", "Learner", "LearnerState", "SpatialLearner"]


@dataclass(frozen=True, eq=False)
class LearnerState:
    """Everything a learner needs to continue training exactly where it stopped."""

    weights: Mapping[str, torch.Tensor]
    """Parameter and buffer name -> tensor of every network (``nn.Module.state_dict()``; a
    learner with several networks prefixes the names, e.g. ``value.``, ``target.``)."""
    optimizer: Mapping[str, Any] = field(default_factory=dict)
    """The optimizer's ``state_dict()`` (or a mapping of several): any nesting of tensors,
    mappings, lists, tuples and JSON scalars."""


@runtime_checkable
class Learner(Protocol):
    """Trains a policy's networks from replay batches."""

    def update(self, batch: Batch) -> Mapping[str, float]:
        """One optimisation step on a batch; returns the losses and diagnostics by name."""
        ...

    def state(self) -> LearnerState:
        """The networks' weights and the optimizer state (for checkpoints)."""
        ...

    def load_state(self, state: LearnerState) -> None:
        """Continue from a saved state: the next :meth:`update` is the one that would have followed."""
        ...

    def policy_weights(self) -> Mapping[str, torch.Tensor]:
        """The weights a rollout worker's policy needs (CPU tensors; a subset of the state)."""
        ...


@runtime_checkable
class SpatialLearner(Learner, Protocol):
    """A learner of a spatial-action-map policy: recorded actions are encoded on its transforms."""

    transforms: TransformSet
    """The transform set its policy chooses actions on (offline data, ``train.data``)."""
    kinds: tuple[PrimitiveKind, ...]
    """The primitives its policy chooses: recorded steps of others are not trained on."""


@runtime_checkable
class CheckedLearner(Learner, Protocol):
    """A learner whose heads can be checked on held-out transitions (:mod:`.heldout`)."""

    def head_targets(self, batch: Batch) -> Mapping[str, np.ndarray]:
        """Head name -> (B,) what the head regresses, from the batch's reward-term columns only."""
        ...

    def head_predictions(self, batch: Batch) -> Mapping[str, np.ndarray]:
        """Head name -> (B,) the head's prediction for each transition (no training, no grad)."""
        ...
