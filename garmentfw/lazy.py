"""Packages whose public names load on first access (keeps ``import garmentfw.x`` light)."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: Mapping[str, str]) -> tuple[
        list[str], Callable[[str], Any], Callable[[], list[str]]]:
    """``__all__``, ``__getattr__`` and ``__dir__`` of a package that loads names on access.

    Args:
        package: The package's ``__name__``.
        exports: Public name -> module that defines it (absolute, or relative to ``package``
            with a leading dot).

    Use as ``__all__, __getattr__, __dir__ = lazy_exports(__name__, {...})``.

    """
    names = sorted(exports)

    def getattr_(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(module, package), name)

    def dir_() -> list[str]:
        return list(names)

    return names, getattr_, dir_
