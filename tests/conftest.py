"""Shared fixtures for the core tests.

With ``GARMENTFW_DISABLE_PLUGIN_AUTOLOAD=1`` (only the core installed, or only its components
loaded) a test that fails because it needs a plugin's component, recipe or module is reported
as skipped, naming what it needed; every other failure stays a failure.
"""

from __future__ import annotations

import re

import pytest

_NEEDS_PLUGIN = re.compile(
    r"\(install the plugin that provides it|No module named '(garmentfw_\w+)'|unknown recipe '\w+'")


@pytest.fixture(autouse=True)
def _fresh_registry():
    """Every test sees the plugins as installed, with nothing registered in-process left over."""
    from garmentfw.hooks import manager

    manager.reset()
    yield
    manager.reset()


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    """A failure that names a missing plugin is a skip when plugin autoloading is off."""
    report = yield
    from garmentfw.hooks.manager import autoload_disabled

    if report.failed and call.excinfo is not None and autoload_disabled():
        captured = " ".join(content for _, content in report.sections)
        text = f"{call.excinfo.value} {report.longreprtext[-4000:]} {captured[-4000:]}"
        found = _NEEDS_PLUGIN.search(text)
        if found:
            report.outcome = "skipped"
            line = text[max(0, found.start() - 160):found.end() + 40].replace("\n", " ").strip()
            report.longrepr = (str(item.path), item.location[1] or 0, f"needs a plugin: {line}")
    return report
