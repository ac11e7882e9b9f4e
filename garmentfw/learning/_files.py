"""Folders written all at once, and JSON manifests read back with one-line errors."""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from garmentfw.errors import CheckpointError

__all__ = ["atomic_directory", "read_manifest", "write_json"]

def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_directory(path: str | Path, *, overwrite: bool = False) -> Iterator[Path]:
    """Yield an empty hidden sibling folder of ``path``; rename it to ``path`` on success.

    The files are flushed to disk before the rename, so after a crash ``path`` either does not
    exist (or still holds the old folder) or is complete. On an error the sibling is removed;
    a crash may leave it behind as ``.<name>.*.tmp``, which readers never look at.

    Raises:
        CheckpointError: ``path`` exists and ``overwrite`` is False.

    """
    path = Path(path)
    if path.exists() and not overwrite:
        raise CheckpointError(f"{path} already exists; choose a new folder or pass overwrite=True")
    path.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent))
    try:
        yield staging
        for folder, _, files in os.walk(staging):
            for name in files:
                _fsync(Path(folder) / name)
        if path.exists():  # overwrite: the old folder stays whole until the new one is in place
            old = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".old", dir=path.parent))
            os.replace(path, old / path.name)
            os.replace(staging, path)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(staging, path)
        _fsync(path.parent)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def write_json(path: Path, data: Any) -> None:
    """Write ``data`` as indented JSON (it must be JSON-serialisable)."""
    path.write_text(json.dumps(data, indent=1, allow_nan=True) + "\n")


def read_manifest(path: Path, *, what: str, format_name: str, version: int) -> dict[str, Any]:
    """The JSON manifest of a saved folder, checked for its format and version.

    Raises:
        CheckpointError: The manifest is missing, not JSON, or of another format or version.

    """
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise CheckpointError(f"{what} {path.parent} is incomplete or not one: {path.name} is missing") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise CheckpointError(f"{what} {path.parent} is corrupt or truncated ({path.name}: {error})") from None
    if not isinstance(data, dict) or data.get("format") != format_name:
        raise CheckpointError(f"{what} {path.parent}: {path.name} is not a {format_name} manifest")
    if data.get("format_version") != version:
        raise CheckpointError(f"{what} {path.parent} has format version {data.get('format_version')}; "
                              f"this garmentfw reads version {version}")
    return data
