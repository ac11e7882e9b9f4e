"""The core's heuristic folder, registered through the same hook as any plugin."""

from __future__ import annotations

from garmentfw.folding.config import HeuristicFolderConfig
from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_folders() -> dict[str, ComponentFactory]:
    """``folder=heuristic``."""
    return {
        "heuristic": ComponentFactory(
            target="garmentfw.folding.heuristics:HeuristicFolder", config=HeuristicFolderConfig,
            summary="the paper's folds: long sleeve (sleeves in, then in half); pants, skirt "
                    "(halves, then waist down 3/4)"),
    }
