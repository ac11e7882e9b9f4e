"""The report's inputs: finished run directories, each assigned to a row.

An input is ``NAME=RUN_DIR`` (the row ``NAME`` of the catalogue, :mod:`.catalogue`), a
plain ``RUN_DIR`` (its row read from its ``config.yaml`` by the catalogue's ``row_of``), or a
sweep directory (``multirun.yaml`` and the numbered run directories of ``garmentfw run -m``,
each one's row read from its config). A run is finished when it has ``metrics.json`` and its
``run.json`` says ``finished``. Bad input raises :class:`ConfigError` before anything is written.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from garmentfw.errors import ConfigError
from garmentfw.report.catalogue import RUNS, Catalogue

__all__ = ["Missing", "Selection", "RunRecord", "select_runs"]

_NAMED = "give NAME=RUN_DIR with NAME one of: "


@dataclass(frozen=True)
class RunRecord:
    """A finished run and the row it fills."""

    key: str
    """Row key (of the report's catalogue)."""
    path: Path
    """The run directory."""
    summary: dict[str, Any] = field(repr=False)
    """``metrics.json``."""
    info: dict[str, Any] = field(repr=False)
    """``run.json`` (provenance and status; empty when the run wrote none)."""
    config: dict[str, Any] = field(repr=False)
    """``config.yaml``, the resolved config, as plain data."""
    config_text: str = field(repr=False)
    """``config.yaml`` as written."""
    named: bool = False
    """The user named the row (else it was read from the config)."""
    label: str = ""
    """How the page names the row (the catalogue's label)."""


@dataclass(frozen=True)
class Missing:
    """A named row whose run is not there (``--allow-missing``)."""

    key: str
    path: Path
    reason: str


@dataclass(frozen=True)
class Selection:
    """The runs of the report, by row, and what was left out."""

    runs: dict[str, RunRecord]
    """Row key -> its run (the first given for that row)."""
    missing: dict[str, Missing]
    """Row key -> why its named run is not there."""
    skipped: tuple[tuple[Path, str], ...]
    """(run directory, why it is not shown): a second run for a row already filled."""


def _problem(path: Path) -> str | None:
    """Why ``path`` is not a finished run directory (a few words), or None."""
    if not path.is_dir():
        return "no such folder"
    if not (path / "metrics.json").is_file():
        return "no metrics.json: not a finished garmentfw eval/run directory"
    if not (path / "config.yaml").is_file():
        return "no config.yaml"
    status = _read_json(path / "run.json").get("status") if (path / "run.json").is_file() else None
    if status not in (None, "finished"):
        return f"not finished (run.json status: {status})"
    return None


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as error:
        raise ConfigError(f"{path} cannot be read as JSON ({error}); rerun that run or leave it out") from None
    return data if isinstance(data, dict) else {}


def _config(path: Path) -> tuple[str, dict[str, Any]]:
    text = (path / "config.yaml").read_text()
    try:
        config = yaml.safe_load(text) or {}
    except yaml.YAMLError as error:
        raise ConfigError(f"{path / 'config.yaml'} is not valid YAML ({error}); leave the run out") from None
    return text, config if isinstance(config, dict) else {}


def _load(key: str, path: Path, *, named: bool, label: str) -> RunRecord:
    text, config = _config(path)
    info = _read_json(path / "run.json") if (path / "run.json").is_file() else {}
    return RunRecord(key=key, path=path, summary=_read_json(path / "metrics.json"), info=info,
                     config=config, config_text=text, named=named, label=label)


def _sweep_runs(path: Path) -> list[Path]:
    """The run directories of a sweep directory, in job order."""
    found = [p for p in path.iterdir() if p.is_dir() and (p / "config.yaml").is_file()
             and p.name.split("_", 1)[0].isdigit()]
    return sorted(found, key=lambda p: int(p.name.split("_", 1)[0]))


def _inferred(path: Path, catalogue: Catalogue, *, allow_missing: bool) -> tuple[str, str | None]:
    """The row of an unnamed run from its config, and why it is not finished (None if it is)."""
    problem = _problem(path)
    if problem and not (allow_missing and (path / "config.yaml").is_file()):
        raise ConfigError(f"{path}: {problem}; give a finished run directory or a sweep directory"
                          + (" (or --allow-missing to show it as not run)" if (path / "config.yaml").is_file() else ""))
    _, config = _config(path)
    key = catalogue.row_of(config)
    if key is not None:
        key = catalogue.canonical_key(key)
    if key is None:
        policy = (config.get("policy") or {}).get("name")
        category = (config.get("task") or {}).get("category")
        raise ConfigError(f"cannot tell which row {path} is (policy {policy}, task.category "
                          f"{category}); {_NAMED}{catalogue.known()}")
    return key, problem


def select_runs(items: Sequence[str], *, allow_missing: bool = False, catalogue: Catalogue = RUNS) -> Selection:
    """The runs of ``items`` (``NAME=RUN_DIR``, ``RUN_DIR`` or a sweep directory), by row.

    Args:
        items: The command line's inputs, in order; the first run given for a row fills it.
        allow_missing: A named run that is missing or unfinished, or an unfinished run whose
            config names its row (a sweep's failed job), becomes a "not run" row instead of an
            error.
        catalogue: The rows there are and how a config picks one (:mod:`.catalogue`).

    Raises:
        ConfigError: An unknown row name, a row named twice, a missing or unfinished run (unless
            ``allow_missing`` and named), or a run whose row cannot be read from its config.

    """
    if not items:
        raise ConfigError("garmentfw report needs at least one RUN_DIR, sweep directory or NAME=RUN_DIR")
    runs: dict[str, RunRecord] = {}
    missing: dict[str, Missing] = {}
    skipped: list[tuple[Path, str]] = []
    named_keys: set[str] = set()
    for item in items:
        name, sep, folder = item.partition("=")
        if sep:
            key = catalogue.canonical_key(name)
            if key is None or not folder:
                raise ConfigError(f"{item!r}: unknown row {name!r}; {_NAMED}{catalogue.known()}")
            if key in named_keys:
                raise ConfigError(f"row {key!r} is named twice; give one run per row")
            named_keys.add(key)
            path = Path(folder)
            problem = _problem(path)
            if problem and not allow_missing:
                raise ConfigError(f"{path}: {problem}; give a finished run directory as {name}=RUN_DIR "
                                  "(or --allow-missing to show it as not run)")
            if problem:
                missing[key] = Missing(key, path, problem)
                continue
            if key in runs:
                skipped.append((runs[key].path, f"row {key} is named as {path}"))
            runs[key] = _load(key, path, named=True, label=catalogue.row(key).label)
            continue
        path = Path(item)
        if not path.exists():
            raise ConfigError(f"{path} does not exist; give a finished run directory, a sweep "
                              "directory (multirun.yaml) or NAME=RUN_DIR")
        members = _sweep_runs(path) if (path / "multirun.yaml").is_file() else [path]
        if not members:
            raise ConfigError(f"sweep directory {path} holds no run directory (N_... with config.yaml)")
        for member in members:
            key, problem = _inferred(member, catalogue, allow_missing=allow_missing)
            if problem:  # an unfinished job of a sweep, shown as not run
                missing.setdefault(key, Missing(key, member, problem))
                continue
            if key in runs:
                skipped.append((member, f"row {key} is already filled by {runs[key].path}"))
                continue
            runs[key] = _load(key, member, named=False, label=catalogue.row(key).label)
    missing = {key: gap for key, gap in missing.items() if key not in runs}
    return Selection(runs=runs, missing=missing, skipped=tuple(skipped))
