"""FlingBot's settings (light import, no torch): fling only, one value map, its transform set.

FlingBot (Ha and Song, CoRL 2021) flings only, scores a fling by a residual convolution stack
that outputs one value map per transformed image, and is trained on the change of coverage
(reward ``coverage``). The network sizes are presets (:data:`PRESETS`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from garmentfw.errors import ConfigError
from garmentfw.spatial.transforms import TransformSet
from garmentfw.valuemaps.config import Runtime, ValueMapConfig, check_choice

__all__ = ["PRESETS", "REWARD_TERM", "TRANSFORMS", "FlingBotConfig", "ResidualPreset"]

REWARD_TERM = "delta_coverage"
"""The reward term the value map regresses: the change of ``C / C_max`` (reward ``coverage``)."""


@dataclass(frozen=True)
class ResidualPreset:
    """Shape of the residual value network."""

    width: int
    """Channels of every residual block."""
    blocks: int
    """Residual blocks (two 3x3 convolutions each)."""
    stem_stride: int
    """Downsampling of the first convolution; the map is upsampled bilinearly to the image."""


PRESETS: dict[str, ResidualPreset] = {
    "paper": ResidualPreset(width=64, blocks=8, stem_stride=2),
    "cpu": ResidualPreset(width=32, blocks=4, stem_stride=4),
}
"""Network presets by name. ``paper`` is our size for a GPU (the reference's exact depth is not
carried over); ``cpu`` decides in well under a second on two cores (``garmentfw bench policy``)."""

TRANSFORMS = TransformSet(rotations_rad=tuple(np.radians(np.linspace(-90.0, 90.0, 17)).tolist()),
                          scales=(1.0, 1.5, 2.0, 2.5, 2.75), name="flingbot")
"""FlingBot's transform set (``policy.transforms=flingbot``): fling only, 17 rotations over
[-90, 90] deg x scales {1, 1.5, 2, 2.5, 2.75}."""


@dataclass
class FlingBotConfig(ValueMapConfig):
    """FlingBot policy and learner settings.

    The common ones are :class:`garmentfw.valuemaps.ValueMapConfig`'s.
    """

    SHIPPED: ClassVar[Path | None] = Path(__file__).resolve().parent / "checkpoints"
    ARCHITECTURE: ClassVar[tuple[str, ...]] = ("preset",)

    transforms: str = TRANSFORMS.name
    """Transform set (:data:`TRANSFORMS`)."""
    primitives: tuple[str, ...] = ("fling",)
    """FlingBot flings only."""
    preset: str = "cpu"
    """Network preset: ``cpu`` or ``paper`` (:data:`PRESETS`)."""
    runtime: Runtime = Runtime.TORCH
    """Eager torch: its residual stack runs slower in ONNX Runtime (``garmentfw bench runtime``)."""
    reward_term: str = REWARD_TERM
    """The reward term its one map regresses, a key of the transitions' reward terms:
    ``delta_coverage`` (FlingBot, with ``reward=coverage``) or e.g. ``delta_r_cik`` (with
    ``reward=cik``: FlingBot's network and transforms on APS-Net's reward)."""

    def __post_init__(self) -> None:
        super().__post_init__()
        check_choice("preset", self.preset, PRESETS)
        if tuple(self.primitives) != ("fling",):
            raise ConfigError(f"policy.primitives = {list(self.primitives)}: FlingBot flings only "
                              "(use policy=sfling or policy=apsnet for pick-and-place)")

    @property
    def head_name(self) -> str:
        """Name of the one map: ``coverage`` for FlingBot's own term, else the term's name."""
        return "coverage" if self.reward_term == REWARD_TERM else self.reward_term

    @property
    def network(self) -> ResidualPreset:
        """The network preset."""
        return PRESETS[self.preset]
