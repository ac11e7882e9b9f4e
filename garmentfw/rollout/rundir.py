"""The run directory: created and checked before anything runs, its status in ``run.json``.

``run.json`` holds the run's provenance plus ``status``: ``running`` while it runs, then
``finished`` (``metrics.json`` is complete) or ``failed`` (with ``error``, the one-line
message), so a failed run never looks like a finished one.
"""

from __future__ import annotations

import contextlib
import json
from pathlib import Path
from typing import Any

from garmentfw.errors import ConfigError
from garmentfw.validation import check_output_dir

__all__ = [
    "RUN_SUBFOLDERS",
    "check_run_dir",
    "mark_failed",
    "mark_finished",
    "prepare_run_dir",
    "read_status",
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


def write_status(run_dir: Path, provenance: dict[str, Any], status: str, **extra: Any) -> None:
    """Write ``run.json``: ``provenance`` plus ``status`` (running, finished, failed)."""
    record = {**provenance, "status": status, **extra}
    tmp = run_dir / "run.json.tmp"
    tmp.write_text(json.dumps(record, indent=2))
    tmp.replace(run_dir / "run.json")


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
    """Record that the run failed, with the error's first line; recorded episodes stay.

    Best effort: when ``run.json`` cannot be written (the folder went away or read-only), the
    original error is what the caller reports, so this one is dropped.
    """
    message = (str(error).splitlines() or [type(error).__name__])[0]
    reason = "interrupted" if isinstance(error, KeyboardInterrupt) else message
    with contextlib.suppress(OSError):
        write_status(run_dir, provenance, "failed", error=reason)
