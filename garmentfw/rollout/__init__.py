"""The rollout loop and the runner that executes a recipe's episodes."""

from garmentfw.rollout.episode import EpisodeResult, measure, run_episode

__all__ = ["EpisodeResult", "measure", "run_episode"]
