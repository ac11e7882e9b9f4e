"""Stored task sets: compact ``.npz`` files with SHA-256 checksums, and their loader.

A task set file holds, per task, the generator inputs (category, split, difficulty, index) and
the settled initial particle positions quantised to int16 steps of ``QUANTUM_M``. The task specs
themselves are regenerated from the inputs by :func:`garmentfw.tasks.make_task`: the file holds
split and difficulty as their string values and no crumple records (they follow from the seed).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import zipfile
import zlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from garmentfw.errors import ConfigError
from garmentfw.tasks.generate import make_task
from garmentfw.types import Difficulty, Split, TaskSpec

__all__ = ["CHECKSUMS", "QUANTUM_M", "dataset_dir", "load_task_set", "save_task_set", "sha256"]

QUANTUM_M = 5e-5
"""Quantisation step of stored positions, metres (int16 covers +-1.6 m)."""
CHECKSUMS = "checksums.json"
"""Name of the checksum file beside the task sets."""
_FORMAT = 1


def dataset_dir() -> Path:
    """The ``datasets/`` folder of the source tree (the shipped test sets)."""
    return Path(__file__).resolve().parents[2] / "datasets"


def sha256(path: Path) -> str:
    """Hex SHA-256 of a file."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def set_name(category: str, split: Split | str = Split.TEST,
             difficulty: Difficulty | str = Difficulty.HARD) -> str:
    """File name of a task set, e.g. ``towel_test_hard.npz``."""
    return f"{category}_{split}_{difficulty}.npz"


def save_task_set(path: Path, tasks: Sequence[TaskSpec], positions: Sequence[np.ndarray],
                  indices: Sequence[int]) -> str:
    """Write a task set and record its checksum in ``checksums.json`` beside it.

    Args:
        path: Output ``.npz`` path.
        tasks: The tasks (all of one category, split and difficulty).
        positions: (N, 3) settled initial positions per task, metres.
        indices: Generator index of each task.

    Returns:
        The file's SHA-256.

    """
    path = Path(path)
    first = tasks[0]
    meta = {"format": _FORMAT, "category": str(first.garment.category),
            "split": str(first.garment.split), "difficulty": str(first.difficulty),
            "resolution_m": first.garment.resolution_m, "indices": [int(i) for i in indices],
            "task_ids": [t.task_id for t in tasks], "quantum_m": QUANTUM_M}
    flat = np.concatenate([np.asarray(p, np.float64) for p in positions])
    if np.abs(flat).max() >= 32767 * QUANTUM_M:
        raise ConfigError("positions exceed the +-1.6 m range of the task set format")
    counts = np.array([len(p) for p in positions], np.int32)
    tmp = path.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, meta=np.frombuffer(json.dumps(meta).encode(), np.uint8),
                        counts=counts, positions=np.round(flat / QUANTUM_M).astype(np.int16))
    tmp.replace(path)
    digest = sha256(path)
    sums_path = path.parent / CHECKSUMS
    sums = json.loads(sums_path.read_text()) if sums_path.exists() else {}
    sums[path.name] = digest
    sums_path.write_text(json.dumps(dict(sorted(sums.items())), indent=1) + "\n")
    return digest


_REGENERATE = "regenerate it with `python -m garmentfw_sapien_cloth.solver.testsets`"


def load_task_set(path: Path, *, verify: bool = True) -> list[TaskSpec]:
    """Load a stored task set as TaskSpecs with ``initial_positions`` set.

    Raises:
        ConfigError: Missing file, missing checksum file or entry, checksum mismatch (a corrupt
            or edited file; restore it from version control or regenerate it with
            ``python -m garmentfw_sapien_cloth.solver.testsets``), an archive that cannot be
            read, or a file whose meshes no longer match the garment templates.

    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"task set {path.resolve()} not found; {_REGENERATE}")
    if verify:
        _verify(path)
    meta, counts, quantised = _read(path)
    offsets = np.concatenate([[0], np.cumsum(counts)])
    tasks = []
    for k, index in enumerate(meta["indices"]):
        task = make_task(meta["category"], meta["split"], index, difficulty=meta["difficulty"],
                         resolution_m=meta["resolution_m"])
        pos = (quantised[offsets[k]: offsets[k + 1]].astype(np.float64)
               * meta["quantum_m"]).astype(np.float32)
        from garmentfw.garments import build_mesh

        if build_mesh(task.garment).particle_count != len(pos):
            raise ConfigError(f"task set {path}: task {task.task_id} has {len(pos)} particles "
                              f"but its template builds a different mesh; {_REGENERATE}")
        tasks.append(dataclasses.replace(task, initial_positions=pos))
    return tasks


def _verify(path: Path) -> None:
    """Compare the file's SHA-256 with its entry in ``checksums.json`` beside it."""
    sums_path = path.parent / CHECKSUMS
    if not sums_path.is_file():
        raise ConfigError(f"task set {path}: the checksum file {sums_path} is missing; restore it "
                          f"from version control or {_REGENERATE}")
    try:
        sums = json.loads(sums_path.read_text())
    except (ValueError, UnicodeDecodeError) as error:
        raise ConfigError(f"checksum file {sums_path} is not valid JSON ({error}); restore it "
                          f"from version control or {_REGENERATE}") from error
    expected, actual = sums.get(path.name) if isinstance(sums, dict) else None, sha256(path)
    if expected is None:
        raise ConfigError(f"task set {path}: no checksum for {path.name} in {sums_path}; "
                          f"restore the file from version control or {_REGENERATE}")
    if expected != actual:
        raise ConfigError(
            f"checksum mismatch for task set {path}: expected {str(expected)[:16]}..., got "
            f"{actual[:16]}...; the file is corrupt or was edited: restore it from version "
            f"control or {_REGENERATE}")


_META_FIELDS = frozenset({"category", "split", "difficulty", "resolution_m", "indices", "quantum_m"})


def _read(path: Path) -> tuple[dict[str, Any], np.ndarray, np.ndarray]:
    """The metadata, per-task particle counts and quantised positions of a task set file."""
    try:
        with np.load(path) as data:
            meta = json.loads(bytes(data["meta"]).decode())
            counts, quantised = data["counts"], data["positions"]
        if not isinstance(meta, dict) or meta.get("format") != _FORMAT:
            raise ValueError(f"format {meta.get('format') if isinstance(meta, dict) else meta!r}"
                             f" is not {_FORMAT}")
        missing = sorted(_META_FIELDS - set(meta))
        if missing:
            raise ValueError(f"no {', '.join(missing)} in its metadata")
        if int(np.sum(counts)) != len(quantised) or len(counts) != len(meta["indices"]):
            raise ValueError("the particle counts do not match the positions")
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, zlib.error) as error:
        raise ConfigError(f"task set {path} is corrupt, its archive cannot be read "
                          f"({type(error).__name__}: {error}); restore it from version control or "
                          f"{_REGENERATE}") from error
    return meta, counts, quantised
