"""Finished evaluation runs on the fake simulator, for tests of what reads run directories (the report)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["FAKE_EVAL", "fake_eval_runs"]

FAKE_EVAL = ("sim=fake", "task=fake", "episodes=3", "max_steps=2", "num_workers=1", "snapshots=false")
"""Overrides of the eval recipe that make a run of seconds."""

_RUNS = {"random": ("policy=random", "recorder=mcap"),
         "scripted": ("policy=scripted", "recorder=none"),
         "other": ("policy=random", "recorder=mcap", "seed=1")}


def fake_eval_runs(root: Path) -> dict[str, Path]:
    """Three finished runs under ``root``, by name: their run directories.

    ``random`` (recorded), ``scripted`` (not recorded) and ``other`` (random, seed 1, recorded).
    """
    from garmentfw.config.recipes import compose_recipe
    from garmentfw.rollout.runner import run_recipe

    made = {}
    for name, extra in _RUNS.items():
        run_recipe(compose_recipe("eval", [*FAKE_EVAL, *extra]), root / name)
        made[name] = root / name
    return made
