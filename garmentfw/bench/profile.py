"""The training rate and the profile of a training step, from a real run's ``train_log.jsonl``.

:func:`training_run` runs ``garmentfw train`` with a policy's cpu recipe: its shipped ``cpu``
weights, mostly greedy steps (``policy.epsilon_start=0.1``), every episode recorded, the
learner on the same machine as the rollout workers. :func:`profile` reads the run's log: the
rate counts the environment steps after the first ``skip_steps`` (worker start-up and the
learner's warm-up are left out) over the wall time they took, and each part of a step is the
sum of its :mod:`garmentfw.timing` spans over those episodes divided by their steps.

Parts run in two kinds of process. A rollout worker's (``reset``, ``decision``, ``primitive``,
``metrics``, ``reward``, ``record`` and their children) add up to its episodes' wall time,
what is left being ``other``; the driver's (``wait`` for a worker, ``transfer`` of the
episode, ``buffer``, learner ``update``, weight ``push`` and ``submit``, ``log``,
``checkpoint``) add up to the run's wall time. With ``N`` workers on ``N`` cores a worker's
step takes ``N`` x 3600 / rate seconds when nothing waits.
"""

from __future__ import annotations

import json
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from garmentfw.timing import SPAN_PREFIX, exclusive

__all__ = ["COUNTED", "DRIVER_PARTS", "WORKER_PARTS", "format_profile", "profile", "training_run"]

WORKER_PARTS = ("reset", "decision", "primitive", "metrics", "reward", "record")
"""The top-level spans of a rollout worker's episode."""
DRIVER_PARTS = ("wait", "transfer", "submit", "buffer", "update", "push", "log", "checkpoint")
"""The top-level spans of the training driver (the learner's process)."""
COUNTED = ("substeps", "builds")
"""Spans that only count (the solver's substeps and self-collision candidate-list builds)."""


def training_run(policy: str, env_steps: int, run_dir: Path, *, workers: int = 2,
                 overrides: Sequence[str] = ()) -> Path:
    """Train ``policy``'s cpu recipe for ``env_steps`` into ``run_dir``; returns its log path."""
    from garmentfw.config.recipes import compose_recipe
    from garmentfw.learning.train import train

    cfg = compose_recipe("config", [f"+train={policy}_cpu", f"train.env_steps={env_steps}",
                                    "policy.checkpoint=cpu", "policy.epsilon_start=0.1",
                                    f"num_workers={workers}", *overrides])
    train(cfg, run_dir)
    return run_dir / "train_log.jsonl"


def _rows(log: Path) -> list[dict[str, Any]]:
    return [row for row in (json.loads(line) for line in log.read_text().splitlines() if line)
            if row.get("phase") != "offline"]


def profile(log: Path, *, skip_steps: int = 100) -> dict[str, Any]:
    """The rate and the per-step parts of a training log (see the module docstring).

    Raises:
        ValueError: The log has no episodes after ``skip_steps`` steps.

    """
    rows = _rows(log)
    start = next((i for i, row in enumerate(rows) if row["env_steps"] >= skip_steps), None)
    if start is None or start == len(rows) - 1:
        raise ValueError(f"{log}: fewer than two episodes after the first {skip_steps} steps; "
                         "run longer (train.env_steps)")
    timed = rows[start + 1:]
    steps = rows[-1]["env_steps"] - rows[start]["env_steps"]
    wall = rows[-1]["wall_s"] - rows[start]["wall_s"]
    totals: dict[str, float] = {}
    for row in timed:
        for key, value in row.items():
            if key.startswith(SPAN_PREFIX):
                name = key.removeprefix(SPAN_PREFIX)
                totals[name] = totals.get(name, 0.0) + float(value)
    episode_s = sum(float(row.get("episode_wall_s", 0.0)) for row in timed)
    workers = len({row.get("worker") for row in timed})
    return {
        "log": str(log), "env_steps": steps, "wall_s": wall, "episodes": len(timed),
        "workers": workers, "env_steps_per_h": steps / wall * 3600.0,
        "worker_step_s": episode_s / steps, "driver_step_s": wall / steps,
        "parts_s": {k: v / steps for k, v in sorted(totals.items()) if not k.endswith("#")},
        "self_s": {k: v / steps for k, v in sorted(exclusive(totals).items())},
        "calls": {k.removesuffix("#"): v / steps for k, v in sorted(totals.items())
                  if k.endswith("#")},
    }


def _lines(parts: Mapping[str, float], self_s: Mapping[str, float], roots: Iterable[str],
           whole: float) -> list[str]:
    lines = []
    for root in roots:
        for name in sorted(k for k in parts if (k == root or k.startswith(root + "."))
                           and k.rsplit(".", 1)[-1] not in COUNTED):
            own = self_s.get(name, parts[name])
            lines.append(f"| {name} | "
                         f"{parts[name] * 1e3:.0f} | {own * 1e3:.0f} | "
                         f"{100 * parts[name] / whole:.1f} % |")
    return lines


def _counts(calls: Mapping[str, float]) -> str:
    """The solver's substeps and candidate-list builds per environment step, by phase."""
    phases = sorted({name.rsplit(".", 1)[0] for name in calls if name.endswith(".substeps")})
    words = [f"{phase}: {calls[phase + '.substeps']:.0f} solver substeps per step, "
             f"{calls.get(phase + '.builds', 0.0):.0f} of them rebuilt the self-collision "
             "candidates" for phase in phases]
    return "; ".join(words) + "." if words else "No solver substeps were counted."


def format_profile(result: Mapping[str, Any], title: str) -> str:
    """A Markdown table of :func:`profile`'s result: ms per environment step by part."""
    parts, self_s = result["parts_s"], result["self_s"]
    worker, driver = result["worker_step_s"], result["driver_step_s"]
    head = ["| part | ms per step | ms own | share |", "|---|---|---|---|"]
    worker_sum = sum(parts.get(root, 0.0) for root in WORKER_PARTS)
    driver_sum = sum(parts.get(root, 0.0) for root in DRIVER_PARTS)
    lines = [f"{title}: {result['env_steps_per_h']:.0f} env steps per hour over "
             f"{result['env_steps']} steps ({result['episodes']} episodes, "
             f"{result['workers']} workers)", "",
             f"Rollout worker, {worker * 1e3:.0f} ms per step of its own:", "", *head,
             *_lines(parts, self_s, WORKER_PARTS, worker),
             f"| other | {(worker - worker_sum) * 1e3:.0f} | {(worker - worker_sum) * 1e3:.0f} | "
             f"{100 * (worker - worker_sum) / worker:.1f} % |", "", _counts(result["calls"]), "",
             f"Driver (learner), {driver * 1e3:.0f} ms of wall time per step of the run:", "",
             *head, *_lines(parts, self_s, DRIVER_PARTS, driver),
             f"| other | {(driver - driver_sum) * 1e3:.0f} | {(driver - driver_sum) * 1e3:.0f} | "
             f"{100 * (driver - driver_sum) / driver:.1f} % |"]
    return "\n".join(lines)


def profile_policy(policy: str, env_steps: int, *, workers: int = 2, skip_steps: int = 100,
                   overrides: Sequence[str] = ()) -> dict[str, Any]:
    """:func:`training_run` in a temporary folder, then :func:`profile` of its log."""
    with tempfile.TemporaryDirectory(prefix="garmentfw-profile-") as folder:
        log = training_run(policy, env_steps, Path(folder) / "run", workers=workers,
                           overrides=overrides)
        return {"policy": policy, **profile(log, skip_steps=skip_steps)}
