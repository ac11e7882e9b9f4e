"""The rollout loop and the runner that executes a recipe's episodes."""

from garmentfw.rollout.episode import EpisodeResult, measure, run_episode
from garmentfw.rollout.step import StepOutcome, take_step

__all__ = ["EpisodeResult", "StepOutcome", "measure", "run_episode", "take_step"]
