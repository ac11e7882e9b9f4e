"""Config dataclasses of the registered garment templates (light: no heavy imports)."""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.validation import non_negative, positive, validate

__all__ = ["GarmentTemplateConfig"]


@dataclass
class GarmentTemplateConfig:
    """Which garment template and at which mesh resolution."""

    category: str = "long_sleeve"
    """Garment category: long_sleeve, pants, skirt, tshirt or towel."""
    resolution_m: float = field(default=0.02, metadata=positive("m"))
    """Target edge length of the particle mesh, metres."""
    layer_gap_m: float = field(default=0.015, metadata=non_negative("m"))
    """Gap between the front and back layer in the flat pose, metres."""

    def __post_init__(self) -> None:
        validate(self)
