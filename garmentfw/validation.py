"""Ranges of config fields, declared once next to each field and checked at construction.

A config dataclass (core, plugin or third-party) declares the valid range of a physical or
count field in the field's metadata and checks its instances in ``__post_init__``::

    from dataclasses import dataclass, field

    from garmentfw.validation import at_least, positive, validate

    @dataclass
    class MySimConfig:
        spacing_m: float = field(default=0.02, metadata=positive("m"))
        \"\"\"Particle spacing, metres.\"\"\"
        substeps: int = field(default=4, metadata=at_least(1))
        \"\"\"Solver substeps per step.\"\"\"

        def __post_init__(self) -> None:
            validate(self)

A value out of range raises :class:`garmentfw.errors.ConfigError` in one line that names the
field, the value and the range: ``sim.spacing_m = 0.0 is out of range: must be > 0 m``. The
recipe composer checks every component's fields with :func:`validate_values` before anything is
built, so the message names the field's path in the recipe. ``None`` (an optional field left
unset) is always accepted; a tuple or list is checked element by element.

:func:`check_output_dir` checks, before anything is written, that an output folder a user named
(a run directory, an export root) can be created and written.

This module imports nothing heavy: config modules are imported when the registry starts.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import numbers
import os
import tempfile
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from garmentfw.errors import ConfigError

__all__ = [
    "BOUNDS_KEY",
    "Bounds",
    "at_least",
    "between",
    "check_output_dir",
    "non_negative",
    "parse_choice",
    "positive",
    "validate",
    "validate_values",
]

BOUNDS_KEY = "garmentfw.bounds"
"""Key of a field's :class:`Bounds` in its ``dataclasses.field(metadata=...)``."""


@dataclass(frozen=True)
class Bounds:
    """The valid range of a number: ``low < value`` (or ``<=``) and ``value < high`` (or ``<=``)."""

    low: float | None = None
    """Lower bound; None: unbounded below."""
    high: float | None = None
    """Upper bound; None: unbounded above."""
    low_open: bool = False
    """Exclude ``low`` itself (``> low`` rather than ``>= low``)."""
    high_open: bool = False
    """Exclude ``high`` itself."""
    unit: str = ""
    """Unit shown after the bounds (``m``, ``s``, ``m/s``, ``pixels``); empty for none."""
    integer: bool = False
    """The value must also be a whole number (a count)."""

    def contains(self, value: float) -> bool:
        """Whether ``value`` lies within the bounds (NaN never does)."""
        if math.isnan(value):
            return False
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def describe(self) -> str:
        """The rule in words, e.g. ``must be > 0 m`` or ``must lie in [0, 1]``."""
        unit = f" {self.unit}" if self.unit else ""
        if self.low is not None and self.high is not None:
            left, right = "(" if self.low_open else "[", ")" if self.high_open else "]"
            return f"must lie in {left}{_number(self.low)}, {_number(self.high)}{right}{unit}"
        if self.low is not None:
            return f"must be {'>' if self.low_open else '>='} {_number(self.low)}{unit}"
        if self.high is not None:
            return f"must be {'<' if self.high_open else '<='} {_number(self.high)}{unit}"
        return "any number"


def positive(unit: str = "") -> dict[str, Bounds]:
    """Field metadata for a value that must be greater than zero."""
    return {BOUNDS_KEY: Bounds(low=0.0, low_open=True, unit=unit)}


def non_negative(unit: str = "") -> dict[str, Bounds]:
    """Field metadata for a value that must be zero or more."""
    return {BOUNDS_KEY: Bounds(low=0.0, unit=unit)}


def at_least(low: int, unit: str = "") -> dict[str, Bounds]:
    """Field metadata for a count: a whole number ``>= low``."""
    return {BOUNDS_KEY: Bounds(low=low, unit=unit, integer=True)}


def between(
    low: float, high: float, unit: str = "", *, low_open: bool = False, high_open: bool = False
) -> dict[str, Bounds]:
    """Field metadata for a value in ``[low, high]`` (either end open on request)."""
    return {BOUNDS_KEY: Bounds(low=low, high=high, low_open=low_open, high_open=high_open, unit=unit)}


def validate(config: Any, *, path: str = "") -> None:
    """Check every bounded field of a config dataclass instance, and of those nested in it.

    Args:
        config: A dataclass instance.
        path: Name of ``config`` in messages (``sim``); empty: its class name.

    Raises:
        ConfigError: A field is out of its declared range, or not a number.

    """
    values = {f.name: getattr(config, f.name) for f in dataclasses.fields(config)}
    validate_values(type(config), values, path=path or type(config).__name__)


def validate_values(config_class: type, values: Mapping[str, Any], *, path: str = "") -> None:
    """Check plain values (a composed recipe node) against a config dataclass's bounds.

    Values absent from ``values`` are not checked (the defaults are valid). A nested config
    dataclass (its value a mapping or an instance) is checked under ``<path>.<field>``.

    Args:
        config_class: The config dataclass that declares the bounds.
        values: Field name -> value.
        path: Prefix of the field names in messages (``sim``); empty: the bare field names.

    Raises:
        ConfigError: A value is out of its field's range, or not a number.

    """
    hints = _hints(config_class)
    for f in dataclasses.fields(config_class):
        if f.name not in values:
            continue
        value, where = values[f.name], f"{path}.{f.name}" if path else f.name
        nested = hints.get(f.name)
        if isinstance(nested, type) and dataclasses.is_dataclass(nested):
            if isinstance(value, Mapping):
                validate_values(nested, value, path=where)
            elif dataclasses.is_dataclass(value) and not isinstance(value, type):
                validate(value, path=where)
            continue
        bounds = f.metadata.get(BOUNDS_KEY)
        if bounds is not None:
            _check(where, value, bounds)


def check_output_dir(path: Path | str, *, what: str, hint: str) -> None:
    """Check that the folder ``path`` exists or can be created, and can be written; creates nothing.

    Args:
        path: The folder.
        what: What it is, for the message (``the run directory``, ``OUT_ROOT``).
        hint: What to do instead, ending the message (``choose another with hydra.run.dir=...``).

    Raises:
        ConfigError: ``path`` or a folder above it is a file, or the nearest existing folder
            cannot be written (``/proc``, read-only, no permission).

    """
    path = Path(path)
    existing = path
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise ConfigError(f"cannot write {what} {path}: {existing} is a file, not a folder; {hint}")
    try:  # a real write, not os.access: root passes os.access on read-only and virtual file systems
        os.rmdir(tempfile.mkdtemp(prefix=".garmentfw-probe-", dir=existing))
    except OSError as error:
        raise ConfigError(f"cannot write {what} {path}: no folder can be created in {existing} "
                          f"({error.strerror or error}); {hint}") from None


def _check(where: str, value: Any, bounds: Bounds) -> None:
    if value is None:
        return
    elements = list(value) if isinstance(value, (list, tuple)) else [value]
    rule = bounds.describe() if elements == [value] else f"each {bounds.describe()}"
    for element in elements:
        is_number = isinstance(element, numbers.Real) and not isinstance(element, bool)
        if not is_number or (bounds.integer and not float(element).is_integer()):
            kind = "a whole number" if bounds.integer else "a number"
            raise ConfigError(f"{where} = {value!r} is not {kind}; it {rule}")
        if not bounds.contains(float(element)):
            raise ConfigError(f"{where} = {_shown(value)} is out of range: {rule}")


def _hints(config_class: type) -> dict[str, Any]:
    try:
        return typing.get_type_hints(config_class)
    except (NameError, TypeError):  # an annotation this module cannot resolve: no nesting
        return {}


def _number(bound: float) -> str:
    return f"{bound:g}"


def _shown(value: Any) -> str:
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(_shown(v) for v in value) + ")"
    return repr(float(value)) if isinstance(value, float) else repr(value)


def parse_choice[E: enum.Enum](kind: type[E], value: E | str, what: str) -> E:
    """``value`` as a member of the enum ``kind`` (by value).

    Raises:
        ConfigError: Not one of them; the message names ``what`` and lists the known values.

    """
    try:
        return kind(value)
    except ValueError:
        known = ", ".join(str(m.value) for m in kind)
        raise ConfigError(f"unknown {what} {value!r}; use one of {known}") from None
