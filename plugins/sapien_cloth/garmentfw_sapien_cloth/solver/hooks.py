"""Registration of the solver's components (benchmarks); lazy."""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_benchmarks() -> dict[str, ComponentFactory]:
    """``garmentfw bench cloth``: solver speed vs Newton XPBD; ``--fidelity`` vs Newton VBD."""
    return {
        "cloth": ComponentFactory(
            target="garmentfw_sapien_cloth.solver.bench:main",
            summary="cloth substeps/s vs Newton XPBD (CPU, self-collision); --fidelity vs VBD",
        )
    }
