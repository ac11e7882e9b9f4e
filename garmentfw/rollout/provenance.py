"""What a run records about the software that produced it."""

from __future__ import annotations

import functools
import importlib.metadata
import subprocess
from pathlib import Path

__all__ = ["LIBRARIES", "git_revision", "versions"]


LIBRARIES = ("numpy", "hydra-core", "mcap", "sapien", "torch", "lerobot", "numba")
"""Key libraries whose versions a run records beside the plugins'."""


def versions() -> dict[str, str]:
    """Distribution -> version for the core, every loaded plugin and the key libraries.

    Not cached: the loaded plugins can change within a process (``hooks.manager.reset``).
    """
    from garmentfw.hooks.manager import plugin_distributions

    found = {"garmentfw": importlib.metadata.version("garmentfw"), **plugin_distributions()}
    for name in LIBRARIES:
        try:
            found[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            continue
    return dict(sorted(found.items()))


@functools.cache
def git_revision() -> str:
    """The source checkout's commit (with ``-dirty`` when it has changes), or ``""``."""
    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                              text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""
    return f"{head}-dirty" if dirty else head
