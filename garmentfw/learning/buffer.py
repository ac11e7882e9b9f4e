"""A replay buffer whose configured capacity is its real size.

The reference implementations' buffers grow without bound or silently override their size
flag. Here the capacity is the number of slots allocated up front: a ring that overwrites the
oldest transition, ``len()`` never above the capacity, and :meth:`ReplayBuffer.memory_bytes`
the storage's real size from the first transition on.

Columns are NumPy arrays (in memory, or ``.npy`` memory maps in a folder), laid out by
:class:`~garmentfw.learning.transitions.TransitionSchema`; sampling draws slot indices from the
caller's :class:`numpy.random.Generator`, so the same seed over the same contents gives the same
batch. Saving writes ``.npy`` files and a JSON manifest, never a pickle.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from garmentfw.errors import CheckpointError
from garmentfw.learning._files import atomic_directory, read_manifest, write_json
from garmentfw.learning.transitions import Batch, Transition, TransitionSchema

__all__ = ["ReplayBuffer"]

_FORMAT, _VERSION, _MANIFEST = "garmentfw-replay-buffer", 1, "buffer.json"


def _file_name(column: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", column) + ".npy"


class ReplayBuffer:
    """A ring of at most ``capacity`` transitions, overwriting the oldest.

    Args:
        capacity: Number of transitions kept (>= 1); the storage for all of them is allocated
            when the first transition arrives (its image size and reward terms fix the columns).
        directory: Folder for the columns as memory-mapped ``.npy`` files (overwritten); None
            keeps them in memory.

    """

    def __init__(self, capacity: int, *, directory: str | Path | None = None) -> None:
        if int(capacity) != capacity or capacity < 1:
            raise ValueError(f"capacity must be a whole number >= 1, got {capacity}")
        self._capacity = int(capacity)
        self._directory = Path(directory) if directory is not None else None
        self._schema: TransitionSchema | None = None
        self._columns: dict[str, np.ndarray] = {}
        self._position = 0
        self._size = 0
        self._added = 0

    @property
    def capacity(self) -> int:
        """Most transitions held."""
        return self._capacity

    @property
    def position(self) -> int:
        """Slot the next transition is written to."""
        return self._position

    @property
    def added(self) -> int:
        """Transitions added since the buffer was created (overwritten ones included)."""
        return self._added

    @property
    def schema(self) -> TransitionSchema | None:
        """The columns' layout; None before the first transition."""
        return self._schema

    def __len__(self) -> int:
        return self._size

    def _allocate(self, schema: TransitionSchema) -> None:
        self._schema = schema
        if self._directory is not None:
            self._directory.mkdir(parents=True, exist_ok=True)
        for name, (shape, dtype) in schema.columns().items():
            full = (self._capacity, *shape)
            if self._directory is None:
                self._columns[name] = np.zeros(full, dtype)
            else:
                self._columns[name] = np.lib.format.open_memmap(
                    self._directory / _file_name(name), mode="w+", dtype=dtype, shape=full)

    def add(self, transition: Transition) -> None:
        """Store a transition in the next slot (the oldest one's once the buffer is full).

        Raises:
            ValueError: Its image size or reward terms differ from the buffer's.

        """
        if self._schema is None:
            self._allocate(TransitionSchema.of(transition))
        assert self._schema is not None
        for name, value in self._schema.row(transition).items():
            self._columns[name][self._position] = value
        self._position = (self._position + 1) % self._capacity
        self._size = min(self._size + 1, self._capacity)
        self._added += 1

    def extend(self, transitions: Iterable[Transition]) -> None:
        """:meth:`add` each transition in order."""
        for transition in transitions:
            self.add(transition)

    def sample_indices(self, batch_size: int, rng: np.random.Generator) -> np.ndarray:
        """(batch_size,) slots drawn uniformly with replacement from the filled ones.

        Raises:
            ValueError: The buffer is empty or ``batch_size`` < 1.

        """
        if self._size == 0:
            raise ValueError("cannot sample from an empty replay buffer; add transitions first")
        if batch_size < 1:
            raise ValueError(f"batch_size must be >= 1, got {batch_size}")
        return rng.integers(0, self._size, size=int(batch_size))

    def get(self, slots: np.ndarray) -> Batch:
        """The columns of the given slots (copies)."""
        slots = np.asarray(slots, dtype=np.int64)
        return {name: np.asarray(column[slots]) for name, column in self._columns.items()}

    def sample(self, batch_size: int, rng: np.random.Generator) -> Batch:
        """A batch of ``batch_size`` transitions drawn uniformly with replacement.

        The same generator state over the same contents gives the same batch.
        """
        return self.get(self.sample_indices(batch_size, rng))

    def _held_slots(self) -> np.ndarray:
        """Slots of every held transition, oldest first."""
        start = self._position if self._size == self._capacity else 0
        return (start + np.arange(self._size)) % self._capacity

    def contents(self) -> Batch:
        """Every held transition, oldest first."""
        return self.get(self._held_slots())

    def columns(self, names: Iterable[str]) -> Batch:
        """The named columns of every held transition, oldest first (copies; no image read)."""
        slots = self._held_slots()
        return {name: np.asarray(self._columns[name][slots]) for name in names
                if name in self._columns}

    def newest(self, count: int) -> Batch:
        """The ``count`` most recently added transitions (all when fewer), oldest first."""
        count = min(int(count), self._size)
        return self.get((self._position - count + np.arange(count)) % self._capacity)

    def memory_bytes(self) -> int:
        """Bytes of the allocated storage (all ``capacity`` slots; 0 before the first add).

        For memory-mapped columns this is the size of their files; the OS pages them in.
        """
        return sum(int(column.nbytes) for column in self._columns.values())

    def save(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write the contents and the write position to a new folder, atomically.

        One ``.npy`` per column (the filled slots, in slot order) and ``buffer.json``.

        Raises:
            CheckpointError: ``path`` exists and ``overwrite`` is False.

        """
        columns: dict[str, Any] = {}
        with atomic_directory(path, overwrite=overwrite) as staging:
            for name, column in self._columns.items():
                target = staging / _file_name(name)
                np.save(target, np.asarray(column[: self._size]), allow_pickle=False)
                columns[name] = {"file": target.name, "bytes": target.stat().st_size}
            write_json(staging / _MANIFEST, {
                "format": _FORMAT, "format_version": _VERSION, "capacity": self._capacity,
                "size": self._size, "position": self._position, "added": self._added,
                "schema": self._schema.to_json() if self._schema is not None else None,
                "columns": columns,
            })
        return Path(path)

    @classmethod
    def load(cls, path: str | Path, *, directory: str | Path | None = None) -> ReplayBuffer:
        """The buffer :meth:`save` wrote, with the same slots, write position and count.

        Args:
            path: The saved folder.
            directory: Storage folder of the new buffer (see the class); None: in memory.

        Raises:
            CheckpointError: A file is missing, truncated or not what the manifest says.

        """
        path = Path(path)
        data = read_manifest(path / _MANIFEST, what="replay buffer", format_name=_FORMAT, version=_VERSION)
        try:
            buffer = cls(int(data["capacity"]), directory=directory)
            size, position = int(data["size"]), int(data["position"])
            if not (0 <= size <= buffer.capacity and 0 <= position < buffer.capacity):
                raise ValueError(f"size {size} / position {position} do not fit capacity {buffer.capacity}")
            if data["schema"] is not None:
                buffer._allocate(TransitionSchema.from_json(data["schema"]))
            for name, column in buffer._columns.items():
                buffer._read_column(path, name, data["columns"][name], size, column)
            buffer._size, buffer._position, buffer._added = size, position, int(data["added"])
        except CheckpointError:
            raise
        except (KeyError, TypeError, ValueError, OSError) as error:
            raise CheckpointError(f"replay buffer {path} is corrupt or truncated "
                                  f"({type(error).__name__}: {error})") from None
        return buffer

    @staticmethod
    def _read_column(path: Path, name: str, entry: dict[str, Any], size: int,
                     column: np.ndarray) -> None:
        file = path / str(entry["file"])
        if not file.is_file() or file.stat().st_size != int(entry["bytes"]):
            found = file.stat().st_size if file.is_file() else "no file"
            raise CheckpointError(f"replay buffer {path} is truncated: {file.name} has {found} bytes, "
                                  f"the manifest says {entry['bytes']}")
        stored = np.load(file, mmap_mode="r", allow_pickle=False)
        if stored.dtype != column.dtype or stored.shape != (size, *column.shape[1:]):
            raise CheckpointError(f"replay buffer {path}: {file.name} holds {stored.dtype} "
                                  f"{stored.shape}, expected {column.dtype} {(size, *column.shape[1:])}")
        column[:size] = stored
