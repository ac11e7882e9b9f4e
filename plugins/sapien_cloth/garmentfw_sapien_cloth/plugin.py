"""Registration of this package's components (lazy: nothing heavy is imported here)."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
