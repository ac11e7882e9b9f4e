"""Cloth Funnels' settings (light import, no torch): two encoders, fling and pick-and-place.

Cloth Funnels (Canberk et al., ICRA 2023) factorizes its value network into a rigid and a
deformable encoder, each with a fling and a place decoder, on RGB plus two coordinate
channels; a primitive's value is ``0.35 rigid + 0.65 deformable``. Each encoder regresses the
decrease of its part of the factorized distance (reward ``funnels``: rigid alignment, then the
residual, the minimum over the x-flipped goal, divided by sqrt(area)).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from garmentfw.spatial.transforms import TransformSet
from garmentfw.validation import between
from garmentfw.valuemaps.config import Target, UNetPreset, ValueMapConfig, check_choice

__all__ = ["ENCODERS", "PRESETS", "TRANSFORMS", "ClothFunnelsConfig"]

ENCODERS = {"rigid": "rigid_decrease", "deformable": "deformable_decrease"}
"""Encoder -> the reward term (of :class:`garmentfw.rewards.FunnelsReward`) it regresses."""

PRESETS: dict[str, UNetPreset] = {
    "paper": UNetPreset(widths=(32, 64, 128, 256, 256), stem_stride=1),
    "cpu": UNetPreset(widths=(12, 24, 48, 64), stem_stride=4),
}
"""Network presets by name: ``paper`` is the published factorized UNet (32-64-128-256-256 at
full resolution), ``cpu`` the strided narrow one of APS-Net's cpu preset."""

TRANSFORMS = TransformSet(  # linspace(-180, 180, 17): both ends kept, as published
    rotations_rad=tuple(np.radians(np.linspace(-180.0, 180.0, 17)).tolist()),
    scales=(1.0, 1.5, 2.0, 2.5, 3.0), fling_half_width_px=16.0, place_distance_px=10.0,
    name="cloth_funnels")
"""Cloth Funnels' transform set (``policy.transforms=cloth_funnels``): 17 rotations over
[-180, 180] deg x scales {1, 1.5, 2, 2.5, 3}; flings use the 9 in [-90, 90]."""


@dataclass
class ClothFunnelsConfig(ValueMapConfig):
    """Cloth Funnels policy and learner settings.

    The common ones are :class:`garmentfw.valuemaps.ValueMapConfig`'s.
    """

    SHIPPED: ClassVar[Path | None] = Path(__file__).resolve().parent / "checkpoints"
    ARCHITECTURE: ClassVar[tuple[str, ...]] = ("preset", "coordinate_channels", "height")

    transforms: str = TRANSFORMS.name
    """Transform set (:data:`TRANSFORMS`)."""
    preset: str = "cpu"
    """Network preset: ``cpu`` or ``paper`` (:data:`PRESETS`)."""
    deformable_weight: float = field(default=0.65, metadata=between(0, 1))
    """Weight of the deformable encoder's map; the rigid one gets ``1 - deformable_weight``."""
    coordinate_channels: bool = True
    """Append two channels of normalised (row, col) to the masked RGB input, as published."""
    height: bool = False
    """Add the masked height above the table (the published input is RGB only)."""
    target: Target = Target.PER_ENCODER
    """``per_encoder``: each encoder regresses its own distance decrease; ``weighted``: the
    weighted value regresses the weighted decrease."""

    def __post_init__(self) -> None:
        super().__post_init__()
        check_choice("preset", self.preset, PRESETS)

    @property
    def network(self) -> UNetPreset:
        """The network preset."""
        return PRESETS[self.preset]

    def encoder_weights(self) -> tuple[float, float]:
        """Weights of the (rigid, deformable) maps in a primitive's value."""
        return (1.0 - self.deformable_weight, self.deformable_weight)
