"""Config dataclasses of the built-in metrics (plain dataclasses; NumPy-free import)."""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.validation import at_least, positive, validate

__all__ = ["DeformableDistanceConfig", "ParticleCoverageConfig", "UnfoldMetricsConfig"]


@dataclass
class ParticleCoverageConfig:
    """FlingBot's camera-independent particle-grid coverage."""

    particle_radius_m: float = field(default=0.01, metadata=positive("m"))
    """Half the side of the square each particle marks, metres (about half the mesh spacing)."""
    grid_size: int = field(default=100, metadata=at_least(1))
    """Cells per side of the grid over the particles' bounding box."""

    def __post_init__(self) -> None:
        validate(self)


@dataclass
class DeformableDistanceConfig:
    """Cloth Funnels' deformable distance."""

    inlier_fraction: float = field(default=0.3, metadata=positive())
    """Alignment inlier threshold as a fraction of ``sqrt(flat area)`` (dimensionless)."""
    iterations: int = field(default=5, metadata=at_least(0))
    """Trimmed refits of the rigid alignment."""

    def __post_init__(self) -> None:
        validate(self)


@dataclass
class UnfoldMetricsConfig:
    """The unfolding metrics of APS-Net's tables: coverage, IoU and keypoint distance."""

    particles: bool = True
    """Also report particle-grid coverage and mean particle distance when a state is present."""
    particle_coverage: ParticleCoverageConfig = field(default_factory=ParticleCoverageConfig)
    """Settings of the particle-grid coverage."""

    def __post_init__(self) -> None:
        validate(self)
