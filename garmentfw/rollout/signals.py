"""SIGINT and SIGTERM as a request to stop at the next point where nothing is lost.

A long run (``garmentfw train``) installs a :class:`StopRequest` around its loop: the first
SIGINT (Ctrl-C) or SIGTERM (a scheduler's stop) only records the request, and the loop stops
when it next looks (:attr:`StopRequest.signal`), after the work in hand is whole (an episode
added to the buffer with its updates), so that what it saves continues exactly. While the loop
only waits (:meth:`StopRequest.interruptible`, e.g. for a worker's episode) the request stops the
wait at once with :class:`KeyboardInterrupt`. A second signal stops at once wherever the loop is
(:attr:`StopRequest.forced`); the last saved state then stands.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType
from typing import Any

__all__ = ["EXIT_CODES", "StopRequest", "terminate_as_interrupt"]

EXIT_CODES = {"SIGINT": 130, "SIGTERM": 143}
"""The exit code of a process stopped by each signal (128 + its number, the shells' convention)."""

_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def terminate_as_interrupt() -> Iterator[None]:
    """Within it SIGTERM raises :class:`KeyboardInterrupt` in the main thread, as SIGINT does.

    So that a scheduler's stop runs the same clean-up (``run.json`` says interrupted, files
    are closed) as Ctrl-C. Does nothing outside the main thread.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _raise_interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt(signal.Signals(signum).name)


class StopRequest:
    """Records SIGINT / SIGTERM while installed (a context manager; main thread only)."""

    def __init__(self) -> None:
        self.signal: str | None = None
        """Name of the first signal received (``SIGINT``, ``SIGTERM``), or None."""
        self.forced = False
        """A second signal came: the loop was cut wherever it was (nothing new can be saved)."""
        self._waiting = False
        self._previous: dict[int, Any] = {}

    def install(self) -> None:
        """Install the handlers (again, e.g. after a library replaced them, as Ray's init does)."""
        if threading.current_thread() is not threading.main_thread():
            return
        for number in _SIGNALS:
            current = signal.getsignal(number)
            if current != self._handle:
                self._previous.setdefault(number, current)
                signal.signal(number, self._handle)

    def __enter__(self) -> StopRequest:
        self.install()
        return self

    def __exit__(self, *exc: object) -> None:
        for number, handler in self._previous.items():
            signal.signal(number, handler)
        self._previous.clear()

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.signal is not None:
            self.forced = True
            raise KeyboardInterrupt(self.signal)
        self.signal = signal.Signals(signum).name
        if self._waiting:
            raise KeyboardInterrupt(self.signal)

    @property
    def exit_code(self) -> int:
        """The conventional exit code of the received signal (130 without one)."""
        return EXIT_CODES.get(self.signal or "SIGINT", 130)

    @contextlib.contextmanager
    def interruptible(self) -> Iterator[None]:
        """A stretch of pure waiting: a request made before or during it stops it at once."""
        if self.signal is not None:
            raise KeyboardInterrupt(self.signal)
        self._waiting = True
        try:
            yield
        finally:
            self._waiting = False
