"""Field-by-field comparison of core records, for round-trip tests of recordings.

Every field of every frozen record is compared, recursively (records, mappings, sequences,
arrays, floats with NaN equal to NaN), so a field added to a record is compared without a
change here; a recording that drops it shows up as a difference.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Collection, Mapping
from typing import Any

import numpy as np

from garmentfw.types import StepRecord

__all__ = ["differences", "step_differences"]


def differences(a: Any, b: Any, prefix: str = "", *, ignore: Collection[str] = ()) -> list[str]:
    """Dotted names of the fields where ``a`` and ``b`` differ (empty when equal).

    Args:
        a: A record (dataclass), mapping, sequence, array or scalar.
        b: The same for the other side.
        prefix: Name of ``a`` and ``b`` in the result.
        ignore: Names (as they appear in the result) not to compare; ``*name`` ignores every
            name that ends in ``name``.

    """
    if prefix in ignore or any(i[0] == "*" and prefix.endswith(i[1:]) for i in ignore if i):
        return []
    if a is None or b is None:
        return [] if a is None and b is None else [prefix]
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        if type(a) is not type(b):
            return [prefix]
        out: list[str] = []
        for field in dataclasses.fields(a):
            out += differences(getattr(a, field.name), getattr(b, field.name),
                               f"{prefix}.{field.name}" if prefix else field.name, ignore=ignore)
        return out
    if isinstance(a, Mapping) or isinstance(b, Mapping):
        if not (isinstance(a, Mapping) and isinstance(b, Mapping)) or set(a) != set(b):
            return [prefix]
        return [d for k in a for d in differences(a[k], b[k], f"{prefix}[{k}]", ignore=ignore)]
    if isinstance(a, list | tuple) and a and dataclasses.is_dataclass(a[0]):
        if not isinstance(b, list | tuple) or len(a) != len(b):
            return [f"{prefix} ({len(a)} != {len(b) if isinstance(b, list | tuple) else '?'})"]
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True))
                for d in differences(x, y, f"{prefix}[{i}]", ignore=ignore)]
    if isinstance(a, np.ndarray | list | tuple) or isinstance(b, np.ndarray | list | tuple):
        x, y = np.asarray(a), np.asarray(b)
        same = x.shape == y.shape and np.array_equal(x, y, equal_nan=x.dtype.kind == "f")
        return [] if same else [prefix]
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
        return []
    return [] if a == b else [prefix]


def step_differences(a: StepRecord, b: StepRecord, *, wall_time: bool = True,
                     ignore: Collection[str] = ()) -> list[str]:
    """Names of the fields where two steps differ.

    ``wall_time=False`` ignores wall-clock times: the step's and those in the primitive's info.
    """
    skip = {*ignore, *(() if wall_time else ("wall_time_s", "*[wall_s]"))}
    return differences(a, b, ignore=skip)
