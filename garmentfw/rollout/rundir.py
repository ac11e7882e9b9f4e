"""The run directory: created and checked before anything runs, its status in ``run.json``.

``run.json`` holds the run's provenance, the ``process`` that runs it (``pid``, ``host``,
``started``: its start in clock ticks since boot, Linux only) and ``status``: ``running`` while it
runs, then ``finished`` (``metrics.json`` is complete), ``interrupted`` (SIGINT or SIGTERM;
``error`` says how to go on) or ``failed`` (with ``error``, the one-line message), so a failed
run never looks like a finished one. A run whose process is gone without a word (killed, the
machine went down) still says ``running``; :func:`run_state` tells it apart.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import socket
from pathlib import Path
from typing import Any

from garmentfw.errors import ConfigError, Interrupted
from garmentfw.validation import check_output_dir

__all__ = [
    "RUN_SUBFOLDERS",
    "check_run_dir",
    "mark_failed",
    "mark_finished",
    "prepare_run_dir",
    "process_start",
    "read_status",
    "this_process",
    "write_status",
]

RUN_SUBFOLDERS = ("episodes", "snapshots")
"""Folders a run writes inside its run directory."""

_HINT = "choose another with hydra.run.dir=<folder>"


def check_run_dir(path: Path, *, what: str = "the run directory", hint: str = _HINT) -> None:
    """Check, creating nothing, that a run can use ``path`` (before Hydra creates it).

    Raises:
        ConfigError: ``path`` or a folder above it is a file, the nearest existing folder
            cannot be written, or ``episodes`` / ``snapshots`` in it are not folders.

    """
    check_output_dir(path, what=what, hint=hint)
    _check_subfolders(path, hint)


def prepare_run_dir(path: Path) -> Path:
    """Create ``path`` (and parents) and check that a run can write there.

    Raises:
        ConfigError: It cannot be created or written, or ``episodes`` / ``snapshots`` in it
            are not folders.

    """
    check_output_dir(path, what="the run directory", hint=_HINT)  # writable, or creatable
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ConfigError(f"cannot write the run directory {path}: {error.strerror or error}; "
                          f"{_HINT}") from None
    _check_subfolders(path, _HINT)
    return path


def _check_subfolders(path: Path, hint: str) -> None:
    for name in RUN_SUBFOLDERS:
        if (path / name).exists() and not (path / name).is_dir():
            raise ConfigError(f"{path / name} exists and is not a folder; move it away or {hint}")


def process_start(pid: int) -> int | None:
    """When process ``pid`` started, in clock ticks since boot (Linux ``/proc``), or None.

    Tells a process from a later one that was given the same pid.
    """
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return int(fields[19])  # field 22 of stat(5), counted after the command name
    except (OSError, IndexError, ValueError):
        return None


def this_process() -> dict[str, Any]:
    """``pid``, ``host`` and ``started`` (:func:`process_start`; None off Linux) of this process."""
    return {"pid": os.getpid(), "host": socket.gethostname(), "started": process_start(os.getpid())}


def write_status(run_dir: Path, provenance: dict[str, Any], status: str, **extra: Any) -> None:
    """Write ``run.json``: ``provenance``, this ``process`` and the ``status``.

    The status is ``running``, ``finished``, ``interrupted`` or ``failed``. Written to a new
    file that then replaces the old; on a full disk the old file is rewritten in place.
    """
    record = {**provenance, "process": this_process(), "status": status, **extra}
    text = json.dumps(record, indent=2)
    tmp = run_dir / "run.json.tmp"
    try:
        tmp.write_text(text)
        tmp.replace(run_dir / "run.json")
    except OSError as error:
        tmp.unlink(missing_ok=True)
        if error.errno not in (errno.ENOSPC, errno.EDQUOT) or not (run_dir / "run.json").is_file():
            raise
        # a full disk has no block for a new file: rewrite the old one in the blocks it holds
        with (run_dir / "run.json").open("r+") as stream:
            stream.write(text)
            stream.truncate()


def read_status(run_dir: Path) -> str | None:
    """The ``status`` in ``run_dir/run.json``; None when there is none (or no readable file)."""
    try:
        status = json.loads((run_dir / "run.json").read_text()).get("status")
    except (OSError, ValueError, AttributeError):
        return None
    return str(status) if status is not None else None


def mark_finished(run_dir: Path, provenance: dict[str, Any]) -> None:
    """Record that the run finished (``metrics.json`` is complete)."""
    write_status(run_dir, provenance, "finished")


def mark_failed(run_dir: Path, provenance: dict[str, Any], error: BaseException) -> None:
    """Record that the run failed or was interrupted, with the error's first line.

    Recorded episodes stay.

    Best effort: when ``run.json`` cannot be written (the folder went away or read-only), the
    original error is what the caller reports, so this one is dropped.
    """
    message = (str(error).splitlines() or [""])[0]
    if isinstance(error, KeyboardInterrupt):
        reason, status = f"interrupted ({message or 'SIGINT'})", "interrupted"
    else:
        reason = message or type(error).__name__
        status = "interrupted" if isinstance(error, Interrupted) else "failed"
    with contextlib.suppress(OSError):
        write_status(run_dir, provenance, status, error=reason)
