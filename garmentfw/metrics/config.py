"""Config dataclasses of the built-in metrics (plain dataclasses; NumPy-free import)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DeformableDistanceConfig", "ParticleCoverageConfig", "UnfoldMetricsConfig"]


@dataclass
class ParticleCoverageConfig:
    """FlingBot's camera-independent particle-grid coverage."""

    particle_radius_m: float = 0.01
    """Half the side of the square each particle marks, metres (about half the mesh spacing)."""
    grid_size: int = 100
    """Cells per side of the grid over the particles' bounding box."""


@dataclass
class DeformableDistanceConfig:
    """Cloth Funnels' deformable distance."""

    inlier_fraction: float = 0.3
    """Alignment inlier threshold as a fraction of ``sqrt(flat area)`` (dimensionless)."""
    iterations: int = 5
    """Trimmed refits of the rigid alignment."""


@dataclass
class UnfoldMetricsConfig:
    """The unfolding metrics of APS-Net's tables: coverage, IoU and keypoint distance."""

    particles: bool = True
    """Also report particle-grid coverage and mean particle distance when a state is present."""
    particle_radius_m: float = 0.01
    """Particle radius of the particle-grid coverage, metres."""
