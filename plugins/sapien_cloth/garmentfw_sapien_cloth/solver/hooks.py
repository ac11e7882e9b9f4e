"""Registration of the solver's components (benchmarks); lazy."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
