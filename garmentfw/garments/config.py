"""Config dataclasses of the registered garment templates (light: no heavy imports)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["GarmentTemplateConfig"]


@dataclass
class GarmentTemplateConfig:
    """Which garment template and at which mesh resolution."""

    category: str = "long_sleeve"
    """Garment category: long_sleeve, pants, skirt, tshirt or towel."""
    resolution_m: float = 0.02
    """Target edge length of the particle mesh, metres."""
    layer_gap_m: float = 0.012
    """Gap between the front and back layer in the flat pose, metres."""
