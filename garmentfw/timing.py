"""Wall-clock spans of the loop's parts, added up per process: the profile of a training step.

The loop, the policies, the simulators and the learner mark their parts with :func:`span`
(``with span("network"): ...``). A span inside another is its part: ``network`` inside
``decision`` is counted as ``decision.network``, and the solver's ``solver`` span is
``primitive.solver`` during a primitive and ``reset.solver`` while a task is crumpled. Each
path adds up its wall time and count in this process until :func:`take` returns the totals
and starts again. A worker takes its totals
after every episode and sends them with the episode, so ``train_log.jsonl`` carries the
profile of each episode (``garmentfw bench workers --profile`` sums it up).

A part's time includes its children's; :func:`exclusive` gives what is left to the part itself. A span costs about a
microsecond (two ``perf_counter`` calls and a dict update), so the parts marked are those that
run a few hundred times per step or less.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager

__all__ = ["SPAN_PREFIX", "add", "exclusive", "merge", "span", "take"]

SPAN_PREFIX = "time."
"""Prefix of the span columns in a training log row (``time.decision`` in seconds)."""

_seconds: dict[str, float] = {}
_counts: dict[str, int] = {}
_open: list[str] = []  # the paths of the spans open now, innermost last


def _path(name: str) -> str:
    return f"{_open[-1]}.{name}" if _open else name


@contextmanager
def span(name: str) -> Iterator[None]:
    """Add the wall time of the ``with`` block to its path's total (seconds) in this process.

    ``name`` has no dots; the path is the open spans' names and ``name``, dot-joined.
    """
    path = _path(name)
    _open.append(path)
    started = time.perf_counter()
    try:
        yield
    finally:
        seconds = time.perf_counter() - started
        _open.pop()
        _seconds[path] = _seconds.get(path, 0.0) + seconds
        _counts[path] = _counts.get(path, 0) + 1


def add(name: str, seconds: float, count: int = 1) -> None:
    """Add ``seconds`` (and ``count`` calls) to ``name`` inside the open spans, timed elsewhere."""
    path = _path(name)
    _seconds[path] = _seconds.get(path, 0.0) + seconds
    _counts[path] = _counts.get(path, 0) + count


def take() -> dict[str, float]:
    """Return the totals of this process since the last call (name -> seconds) and reset them.

    ``<name>#`` holds the number of calls of each name.
    """
    totals: dict[str, float] = dict(_seconds)
    totals.update({f"{name}#": float(count) for name, count in _counts.items()})
    _seconds.clear()
    _counts.clear()
    return totals


def merge(totals: Mapping[str, float], into: dict[str, float]) -> dict[str, float]:
    """Add ``totals`` (a :func:`take` result) into ``into``; returns ``into``."""
    for name, value in totals.items():
        into[name] = into.get(name, 0.0) + float(value)
    return into


def exclusive(totals: Mapping[str, float]) -> dict[str, float]:
    """Name -> seconds left to the part itself: its total less its direct children's.

    A child whose parent has no span of its own is left out of the parent's (there is none).
    """
    names = [n for n in totals if not n.endswith("#")]
    out = {}
    for name in names:
        children = [n for n in names if n.rsplit(".", 1)[0] == name and n != name]
        out[name] = float(totals[name]) - sum(float(totals[c]) for c in children)
    return out
