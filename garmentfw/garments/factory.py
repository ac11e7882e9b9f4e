"""The registered garment-template component: builds meshes and samples shapes of a category."""

from __future__ import annotations

import dataclasses

from garmentfw.garments.build import build_mesh, builtin_template, default_spec, sample_spec
from garmentfw.garments.config import GarmentTemplateConfig
from garmentfw.garments.mesh import GarmentMesh
from garmentfw.types import GarmentSpec, Split

__all__ = ["GarmentTemplate"]


class GarmentTemplate:
    """A built-in category's template as a component: ``sample(split, index)`` and ``build(spec)``.

    A plugin registers a garment of its own with a component that has a ``template``
    (:class:`garmentfw.garments.Template`); :func:`garmentfw.garments.template` finds it by name.
    """

    def __init__(self, config: GarmentTemplateConfig | None = None) -> None:
        """Validate the category (ConfigError lists the known ones)."""
        self.config = config or GarmentTemplateConfig()
        self.template = builtin_template(self.config.category)

    def default(self) -> GarmentSpec:
        """The spec at the centre of the training region."""
        return default_spec(self.template.category, resolution_m=self.config.resolution_m)

    def sample(self, split: Split | str, index: int) -> GarmentSpec:
        """The ``index``-th shape of ``split`` (``train`` or ``test``)."""
        return sample_spec(self.template.category, split, index,
                           resolution_m=self.config.resolution_m)

    def build(self, spec: GarmentSpec | None = None) -> GarmentMesh:
        """The mesh of ``spec`` (the default shape if None) at this template's resolution."""
        spec = spec or self.default()
        if spec.resolution_m != self.config.resolution_m:
            spec = dataclasses.replace(spec, resolution_m=self.config.resolution_m)
        return build_mesh(spec, layer_gap_m=self.config.layer_gap_m)
