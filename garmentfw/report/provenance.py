"""Where every row's numbers come from: the run, its code, its config and its checkpoints."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import yaml

from garmentfw.report.checkpoints import CheckpointInfo, budget_text, checkpoints_of
from garmentfw.report.runs import RunRecord

__all__ = ["Provenance", "provenance_of"]


@dataclass(frozen=True)
class Provenance:
    """A run's provenance, as the page shows it."""

    key: str
    label: str
    run_dir: str
    git_revision: str
    """The source revision the run was made at (``-dirty``: with uncommitted changes)."""
    versions: Mapping[str, str] = field(default_factory=dict)
    """Distribution -> version, as ``run.json`` recorded them."""
    seed: int | None = None
    num_workers: int | None = None
    episodes: int = 0
    wall_time_s: float = 0.0
    """Sum of the episodes' wall times, seconds (on its workers, not the run's elapsed time)."""
    overrides: tuple[str, ...] = ()
    """The run's Hydra overrides (``.hydra/overrides.yaml``), when it has them."""
    config_text: str = ""
    checkpoints: tuple[CheckpointInfo, ...] = ()
    budget: str = ""
    named: bool = False
    """The user named the row (else it was read from the config)."""


def _overrides(run: RunRecord) -> tuple[str, ...]:
    path = run.path / ".hydra" / "overrides.yaml"
    try:
        found = yaml.safe_load(path.read_text()) if path.is_file() else None
    except (OSError, yaml.YAMLError):
        return ()
    return tuple(str(o) for o in found) if isinstance(found, list) else ()


def _int(value: Any) -> int | None:
    return int(value) if isinstance(value, int | float) else None


def provenance_of(run: RunRecord, *, reference_steps: int | None = None) -> Provenance:
    """The provenance of a run (its ``run.json``, config, overrides and checkpoints).

    ``reference_steps``: the published budget (environment steps) the training budget is a share of.
    """
    episodes = run.summary.get("episodes", [])
    checkpoints = checkpoints_of(run.config)
    return Provenance(
        key=run.key, label=run.label, run_dir=str(run.path),
        git_revision=str(run.info.get("git_revision") or "unknown"),
        versions=dict(run.info.get("versions") or {}), seed=_int(run.info.get("seed", run.config.get("seed"))),
        num_workers=_int(run.info.get("num_workers", run.config.get("num_workers"))),
        episodes=len(episodes), wall_time_s=float(sum(e.get("wall_time_s") or 0.0 for e in episodes)),
        overrides=_overrides(run), config_text=run.config_text, checkpoints=checkpoints,
        budget=budget_text(run.config, infos=checkpoints, reference_steps=reference_steps), named=run.named)
