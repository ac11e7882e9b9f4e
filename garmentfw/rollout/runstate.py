"""Where a run directory stands: its recorded status, and whether its process is still there.

A run killed without a word (SIGKILL, out of memory, the machine went down) leaves ``run.json``
saying ``running``. :func:`run_state` compares the recorded ``process`` (pid, host, start time)
with the processes of this machine: gone (or its pid now another process's) means
``interrupted``. A run on another host cannot be
checked from here and stays ``running``. The last complete episode is the highest episode
whose MCAP file ends with the format's closing magic, and for a training run the last line
of ``train_log.jsonl`` and the progress of ``checkpoints/latest``.
"""

from __future__ import annotations

import json
import os
import socket
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from garmentfw.errors import ConfigError
from garmentfw.rollout.rundir import process_start

__all__ = ["RunState", "describe_run", "run_state"]

_MCAP_MAGIC = b"\x89MCAP0\r\n"


@dataclass(frozen=True)
class RunState:
    """A run directory's state."""

    status: str
    """``running``, ``finished``, ``interrupted``, ``failed`` or ``unknown`` (no readable run.json)."""
    recorded: str
    """The status ``run.json`` records (``running`` for a run whose process is gone)."""
    reason: str
    """Why: the recorded error, or that the process is gone, or where it runs."""
    episodes: int
    """Complete episode files under ``episodes/``."""
    last_episode: str | None
    """Name of the highest complete episode file, or None."""
    training: dict[str, Any] | None
    """For a training run: ``env_steps``, ``updates`` and ``episodes`` of checkpoints/latest
    (or of the log's last line when there is no checkpoint yet), else None."""


def _alive(process: dict[str, Any]) -> bool | None:
    """Whether the recorded process still runs (None: on another host, cannot tell)."""
    if process.get("host") != socket.gethostname():
        return None
    try:
        pid = int(process["pid"])
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # it exists, run by another user
    except (KeyError, TypeError, ValueError):
        return False
    recorded, now = process.get("started"), process_start(pid)
    return recorded is None or now is None or int(recorded) == now  # None: not on Linux


def _complete_episodes(run_dir: Path) -> list[Path]:
    complete = []
    for path in sorted((run_dir / "episodes").glob("*.mcap")):
        try:
            with path.open("rb") as stream:
                stream.seek(max(0, path.stat().st_size - len(_MCAP_MAGIC)))
                if stream.read() == _MCAP_MAGIC:
                    complete.append(path)
        except OSError:
            continue
    return complete


def _training(run_dir: Path) -> dict[str, Any] | None:
    latest = run_dir / "checkpoints" / "latest" / "checkpoint.json"
    try:
        progress = json.loads(latest.read_text())["config"]["progress"]
        return {k: int(progress[k]) for k in ("env_steps", "updates", "episodes")}
    except (OSError, ValueError, KeyError, TypeError):
        pass
    try:
        lines = (run_dir / "train_log.jsonl").read_text().splitlines()
        row = json.loads(lines[-1])
        return {"env_steps": int(row["env_steps"]), "updates": int(row["updates"]),
                "episodes": int(row.get("episode", -1)) + 1}
    except (OSError, ValueError, KeyError, IndexError, TypeError):
        return None


def run_state(run_dir: Path) -> RunState:
    """The state of ``run_dir`` (see the module docstring).

    Raises:
        ConfigError: ``run_dir`` is not a folder.

    """
    if not run_dir.is_dir():
        raise ConfigError(f"{run_dir} is not a run directory; give a folder that garmentfw "
                          "run, eval or train wrote")
    try:
        record = json.loads((run_dir / "run.json").read_text())
        recorded = str(record.get("status", "unknown"))
    except (OSError, ValueError, AttributeError):
        record, recorded = {}, "unknown"
    status, reason = recorded, str(record.get("error", ""))
    process = record.get("process") or {}
    if recorded == "running":
        alive = _alive(process) if process else False
        if alive is None:
            reason = f"on host {process.get('host')} (cannot be checked from here)"
        elif not alive:
            status = "interrupted"
            reason = (f"its process {process.get('pid')} on {process.get('host')} is gone"
                      if process else "run.json names no process")
        else:
            reason = f"process {process.get('pid')} on {process.get('host')}"
    episodes = _complete_episodes(run_dir)
    training = _training(run_dir) if record.get("kind") == "train" else None
    return RunState(status, recorded, reason, len(episodes),
                    episodes[-1].name if episodes else None, training)


def describe_run(run_dir: Path) -> str:
    """The report ``garmentfw inspect RUN_DIR`` prints (one line per fact)."""
    state = run_state(run_dir)
    lines = [f"{run_dir}: {state.status}" + (f" ({state.reason})" if state.reason else "")]
    if state.status != state.recorded:
        lines.append(f"run.json says: {state.recorded}")
    lines.append(f"complete episodes: {state.episodes}"
                 + (f", the last {state.last_episode}" if state.last_episode else ""))
    if state.training is not None:
        t = state.training
        resumable = (state.status in ("interrupted", "failed")
                     and (run_dir / "checkpoints" / "latest" / "checkpoint.json").is_file())
        lines.append(f"training: {t['env_steps']} env steps, {t['updates']} updates, "
                     f"{t['episodes']} episodes" + (
                         f"; resume with the same garmentfw train command and "
                         f"train.resume_from={run_dir} hydra.run.dir=NEW_DIR" if resumable else ""))
    return "\n".join(lines)
