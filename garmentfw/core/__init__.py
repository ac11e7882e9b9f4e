"""The interfaces every component implements, one Protocol per module."""

from garmentfw.core.folder import Folder, StepwiseFolder
from garmentfw.core.keypoints import KeypointDetector
from garmentfw.core.policy import Policy, seeded_rng
from garmentfw.core.primitive import Primitive
from garmentfw.core.reward import Metric, Reward
from garmentfw.core.simulator import FrameCallback, ReachMapSimulator, Simulator
from garmentfw.core.sink import EpisodeSink, RunSink
from garmentfw.core.task import TaskSampler, TaskSet

__all__ = [
    "EpisodeSink",
    "Folder",
    "StepwiseFolder",
    "FrameCallback",
    "KeypointDetector",
    "Metric",
    "Policy",
    "Primitive",
    "ReachMapSimulator",
    "Reward",
    "RunSink",
    "Simulator",
    "TaskSampler",
    "TaskSet",
    "seeded_rng",
]
