"""Garment templates: parametric flat patterns, two-layer meshes, keypoints and targets.

Public API::

    spec = sample_spec("long_sleeve", "train", 17)   # or default_spec("pants")
    mesh = build_mesh(spec)                          # GarmentMesh in the canonical flat pose
    goal = target(mesh, top_down_camera())           # GarmentTarget: mask, keypoints, area
"""

from garmentfw.garments.build import (
    DEFAULT_LAYER_GAP_M,
    SPLITS,
    TEST_SHAPES,
    build_mesh,
    default_spec,
    parse_split,
    sample_spec,
    target,
    template,
)
from garmentfw.garments.mesh import BACK, FRONT, SEAM, GarmentMesh
from garmentfw.garments.templates import TEMPLATES, ParamRange, Template

__all__ = [
    "BACK",
    "DEFAULT_LAYER_GAP_M",
    "FRONT",
    "SEAM",
    "SPLITS",
    "TEMPLATES",
    "TEST_SHAPES",
    "GarmentMesh",
    "ParamRange",
    "Template",
    "build_mesh",
    "default_spec",
    "parse_split",
    "sample_spec",
    "target",
    "template",
]
