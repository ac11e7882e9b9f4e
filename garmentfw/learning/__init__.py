"""Learning machinery: transitions, a bounded replay buffer, epsilon schedules, checkpoints.

Names load on first access; torch and safetensors only with the checkpoint functions
(``import garmentfw.learning`` imports neither). See docs/learning.md.
"""

from __future__ import annotations

from garmentfw.lazy import lazy_exports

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
