"""Training checkpoints: safetensors for tensors, JSON for the rest, no pickle.

A checkpoint is a folder::

    checkpoint.json         step, schedule, config, versions, NumPy RNG state, the optimizer
                            state's non-tensor skeleton, and the size and SHA-256 of each file
    weights.safetensors     the learner's network weights
    optimizer.safetensors   the optimizer state's tensors (named by their path, state.0.exp_avg)
    rng.safetensors         the torch generator state (uint8), when one was given
    buffer/                 the replay buffer (ReplayBuffer.save), when one was given
    holdout/                the held-out transitions (ReplayBuffer.save), when given

It is written into a hidden sibling folder and renamed into place, so a crash never leaves a
half-written checkpoint; a missing, truncated or altered file fails to load with a one-line
:class:`~garmentfw.errors.CheckpointError`. Only the CPU generator state is stored (CUDA
generators are not).
"""

from __future__ import annotations

import hashlib
import json
import platform
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import safetensors
import safetensors.torch
import torch

import garmentfw
from garmentfw.errors import CheckpointError, ConfigError
from garmentfw.learning._files import atomic_directory, read_manifest, write_json
from garmentfw.learning._tree import flatten, unflatten
from garmentfw.learning.buffer import ReplayBuffer
from garmentfw.learning.learner import LearnerState
from garmentfw.learning.schedule import EpsilonSchedule

__all__ = ["Checkpoint", "load_checkpoint", "save_checkpoint"]

_FORMAT, _VERSION, _MANIFEST = "garmentfw-checkpoint", 1, "checkpoint.json"
_WEIGHTS, _OPTIMIZER, _RNG, _BUFFER = "weights.safetensors", "optimizer.safetensors", "rng.safetensors", "buffer"
_HOLDOUT = "holdout"
_BIT_GENERATORS = ("PCG64", "PCG64DXSM", "Philox", "SFC64")


@dataclass(frozen=True, eq=False)
class Checkpoint:
    """A loaded checkpoint."""

    step: int
    """Learner steps done when it was saved."""
    learner: LearnerState
    """Network weights and optimizer state (CPU tensors)."""
    schedule: EpsilonSchedule | None = None
    """The exploration schedule, when one was saved."""
    config: Mapping[str, Any] = field(default_factory=dict)
    """The run's config, as plain containers."""
    versions: Mapping[str, str] = field(default_factory=dict)
    """garmentfw, torch, numpy, safetensors and Python versions that wrote it."""
    numpy_rng_state: Mapping[str, Any] | None = None
    """``bit_generator.state`` of the saved NumPy generator."""
    torch_rng_state: torch.Tensor | None = None
    """uint8 state of the saved torch generator."""
    buffer: ReplayBuffer | None = None
    """The replay buffer, when one was saved and loading it was asked for."""
    holdout: ReplayBuffer | None = None
    """The held-out transitions, when they were saved and loading the buffer was asked for."""

    def numpy_rng(self) -> np.random.Generator:
        """A NumPy generator in the saved state.

        Raises:
            CheckpointError: No NumPy generator was saved.

        """
        if self.numpy_rng_state is None:
            raise CheckpointError("this checkpoint holds no NumPy generator state (save it with rng=...)")
        name = self.numpy_rng_state.get("bit_generator")
        if name not in _BIT_GENERATORS:
            raise CheckpointError(f"checkpoint holds a NumPy generator state of unknown kind {name!r}")
        bit_generator = getattr(np.random, name)()
        bit_generator.state = dict(self.numpy_rng_state)
        return np.random.Generator(bit_generator)


def _versions() -> dict[str, str]:
    return {"garmentfw": garmentfw.__version__, "torch": torch.__version__, "numpy": np.__version__,
            "safetensors": safetensors.__version__, "python": platform.python_version()}


def _unshared(tensors: Mapping[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """CPU contiguous tensors, each with storage of its own (safetensors refuses shared ones)."""
    out: dict[str, torch.Tensor] = {}
    seen: set[int] = set()
    for name, tensor in tensors.items():
        t = tensor.detach().cpu().contiguous()
        pointer = t.untyped_storage().data_ptr()
        if pointer in seen or t.untyped_storage().nbytes() != t.nbytes:
            t = t.clone()  # tied weights or a view into a larger storage
        seen.add(t.untyped_storage().data_ptr())
        out[name] = t
    return out


def _sha256(path: Path) -> str:
    with path.open("rb") as file:
        return hashlib.file_digest(file, "sha256").hexdigest()


def _rng_state(rng: np.random.Generator) -> dict[str, Any]:
    state = rng.bit_generator.state
    if state.get("bit_generator") not in _BIT_GENERATORS:
        raise CheckpointError(f"cannot store a {state.get('bit_generator')} generator; use one of "
                              f"{', '.join(_BIT_GENERATORS)} (np.random.default_rng gives PCG64)")
    return json.loads(json.dumps(state))


def save_checkpoint(
    path: str | Path,
    learner: LearnerState,
    *,
    step: int,
    schedule: EpsilonSchedule | None = None,
    config: Mapping[str, Any] | None = None,
    rng: np.random.Generator | None = None,
    torch_rng: torch.Generator | None = None,
    buffer: ReplayBuffer | None = None,
    holdout: ReplayBuffer | None = None,
    overwrite: bool = False,
) -> Path:
    """Write a checkpoint folder atomically (see the module docstring).

    Args:
        path: The folder to create.
        learner: Weights and optimizer state (:meth:`garmentfw.learning.Learner.state`).
        step: Learner steps done.
        schedule: The exploration schedule.
        config: The run's config as plain JSON-serialisable containers.
        rng: A NumPy generator whose state to keep.
        torch_rng: A torch CPU generator whose state to keep (``torch.default_generator`` for
            the global one).
        buffer: The replay buffer to keep (its contents and write position).
        holdout: The held-out transitions to keep (another buffer).
        overwrite: Replace an existing checkpoint at ``path`` (the old one stays whole until the
            new one is in place).

    Raises:
        CheckpointError: ``path`` exists, or the config or a state cannot be stored.

    """
    try:
        tensors, skeleton = flatten(learner.optimizer)
        manifest: dict[str, Any] = {
            "format": _FORMAT, "format_version": _VERSION, "step": int(step),
            "schedule": schedule.state_dict() if schedule is not None else None,
            "config": dict(config or {}), "versions": _versions(),
            "numpy_rng": _rng_state(rng) if rng is not None else None,
            "optimizer": skeleton, "buffer": _BUFFER if buffer is not None else None,
            "holdout": _HOLDOUT if holdout is not None and len(holdout) else None, "files": {},
        }
        json.dumps(manifest)  # fail before anything is written
    except (TypeError, ValueError) as error:
        raise CheckpointError(f"cannot store this checkpoint's state: {error}") from None
    with atomic_directory(path, overwrite=overwrite) as staging:
        files = {_WEIGHTS: _unshared(learner.weights), _OPTIMIZER: _unshared(tensors)}
        if torch_rng is not None:
            files[_RNG] = {"torch": torch_rng.get_state()}
        for name, named in files.items():
            safetensors.torch.save_file(named, str(staging / name))
            manifest["files"][name] = {"bytes": (staging / name).stat().st_size,
                                       "sha256": _sha256(staging / name)}
        if buffer is not None:
            buffer.save(staging / _BUFFER)
        if manifest["holdout"] is not None:
            assert holdout is not None
            holdout.save(staging / _HOLDOUT)
        write_json(staging / _MANIFEST, manifest)  # last: its presence marks a whole checkpoint
    return Path(path)


def _read_tensors(path: Path, name: str, entry: Mapping[str, Any]) -> dict[str, torch.Tensor]:
    file = path / name
    if not file.is_file():
        raise CheckpointError(f"checkpoint {path} is incomplete: {name} is missing")
    size = file.stat().st_size
    if size != int(entry["bytes"]) or _sha256(file) != entry["sha256"]:
        raise CheckpointError(f"checkpoint {path} is corrupt or truncated: {name} has {size} bytes "
                              f"(expected {entry['bytes']}) or another checksum")
    try:
        return safetensors.torch.load_file(str(file))
    except Exception as error:  # safetensors raises its own SafetensorError
        raise CheckpointError(f"checkpoint {path}: {name} is not readable safetensors ({error})") from None


def load_checkpoint(path: str | Path, *, load_buffer: bool = True,
                    buffer_directory: str | Path | None = None) -> Checkpoint:
    """Read a checkpoint :func:`save_checkpoint` wrote.

    Args:
        path: The checkpoint folder.
        load_buffer: Load the replay buffer it holds (if any).
        buffer_directory: Storage folder for the loaded buffer (memory maps); None: in memory.

    Raises:
        CheckpointError: The folder is incomplete, a file is truncated or altered, or it is of
            another format version.

    """
    path = Path(path)
    data = read_manifest(path / _MANIFEST, what="checkpoint", format_name=_FORMAT, version=_VERSION)
    try:
        files = data["files"]
        weights = _read_tensors(path, _WEIGHTS, files[_WEIGHTS])
        optimizer = unflatten(data["optimizer"], _read_tensors(path, _OPTIMIZER, files[_OPTIMIZER]))
        rng = _read_tensors(path, _RNG, files[_RNG])["torch"] if _RNG in files else None
        schedule = EpsilonSchedule.from_state_dict(data["schedule"]) if data["schedule"] else None
        buffer = holdout = None
        if load_buffer and data["buffer"] is not None:
            buffer = ReplayBuffer.load(path / str(data["buffer"]), directory=buffer_directory)
        if load_buffer and data.get("holdout") is not None:
            holdout = ReplayBuffer.load(path / str(data["holdout"]))
        return Checkpoint(
            step=int(data["step"]), learner=LearnerState(weights=weights, optimizer=optimizer),
            schedule=schedule, config=data["config"], versions=data["versions"],
            numpy_rng_state=data["numpy_rng"], torch_rng_state=rng, buffer=buffer,
            holdout=holdout)
    except CheckpointError:
        raise
    except (KeyError, TypeError, ValueError, ConfigError) as error:
        raise CheckpointError(f"checkpoint {path}: {_MANIFEST} is inconsistent "
                              f"({type(error).__name__}: {error})") from None
