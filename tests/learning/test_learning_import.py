"""``import garmentfw.learning`` stays light: torch loads only with the checkpoint functions."""

from __future__ import annotations

import subprocess
import sys

LIGHT = """
import sys
import garmentfw.learning as learning
learning.Transition, learning.ReplayBuffer, learning.EpsilonSchedule, learning.Learner
learning.LearnerState, learning.stack_transitions
heavy = sorted(m for m in ("torch", "safetensors", "torchrl", "tensordict") if m in sys.modules)
assert not heavy, heavy
learning.save_checkpoint
assert "torch" in sys.modules  # the check above can fail
"""


def test_importing_garmentfw_learning_does_not_import_torch():
    result = subprocess.run([sys.executable, "-c", LIGHT], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
