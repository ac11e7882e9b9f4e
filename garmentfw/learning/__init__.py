"""Learning machinery: transitions, a bounded replay buffer, epsilon schedules, checkpoints.

Names load on first access; torch and safetensors only with the checkpoint functions
(``import garmentfw.learning`` imports neither). See docs/learning.md.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.learning.buffer import ReplayBuffer as ReplayBuffer
    from garmentfw.learning.checkpoint import Checkpoint as Checkpoint
    from garmentfw.learning.checkpoint import load_checkpoint as load_checkpoint
    from garmentfw.learning.checkpoint import save_checkpoint as save_checkpoint
    from garmentfw.learning.learner import Learner as Learner
    from garmentfw.learning.learner import LearnerState as LearnerState
    from garmentfw.learning.learner import SpatialLearner as SpatialLearner
    from garmentfw.learning.lerobot_data import is_lerobot_dataset as is_lerobot_dataset
    from garmentfw.learning.lerobot_data import lerobot_transitions as lerobot_transitions
    from garmentfw.learning.offline import OfflineData as OfflineData
    from garmentfw.learning.offline import load_offline as load_offline
    from garmentfw.learning.schedule import EpsilonSchedule as EpsilonSchedule
    from garmentfw.learning.transitions import EPISODE_ID_CHARS as EPISODE_ID_CHARS
    from garmentfw.learning.transitions import KINDS as KINDS
    from garmentfw.learning.transitions import TERM_PREFIX as TERM_PREFIX
    from garmentfw.learning.transitions import Batch as Batch
    from garmentfw.learning.transitions import NotATrainingStepError as NotATrainingStepError
    from garmentfw.learning.transitions import Transition as Transition
    from garmentfw.learning.transitions import TransitionSchema as TransitionSchema
    from garmentfw.learning.transitions import stack_transitions as stack_transitions

_EXPORTS = {
    "Batch": "garmentfw.learning.transitions",
    "EPISODE_ID_CHARS": "garmentfw.learning.transitions",
    "KINDS": "garmentfw.learning.transitions",
    "NotATrainingStepError": "garmentfw.learning.transitions",
    "TERM_PREFIX": "garmentfw.learning.transitions",
    "Transition": "garmentfw.learning.transitions",
    "TransitionSchema": "garmentfw.learning.transitions",
    "stack_transitions": "garmentfw.learning.transitions",
    "ReplayBuffer": "garmentfw.learning.buffer",
    "EpsilonSchedule": "garmentfw.learning.schedule",
    "Learner": "garmentfw.learning.learner",
    "LearnerState": "garmentfw.learning.learner",
    "SpatialLearner": "garmentfw.learning.learner",
    "OfflineData": "garmentfw.learning.offline",
    "load_offline": "garmentfw.learning.offline",
    "is_lerobot_dataset": "garmentfw.learning.lerobot_data",
    "lerobot_transitions": "garmentfw.learning.lerobot_data",
    "Checkpoint": "garmentfw.learning.checkpoint",
    "load_checkpoint": "garmentfw.learning.checkpoint",
    "save_checkpoint": "garmentfw.learning.checkpoint",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
