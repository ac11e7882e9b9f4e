"""Shared fixtures for the core tests."""

from __future__ import annotations

import pytest


@pytest.fixture(autouse=True)
def _fresh_registry():
    """Every test sees the plugins as installed, with nothing registered in-process left over."""
    from garmentfw.hooks import manager

    manager.reset()
    yield
    manager.reset()
