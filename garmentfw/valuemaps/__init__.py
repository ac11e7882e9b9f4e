"""Value-map policies: the machinery APS-Net and its baselines share (needs the ``learning`` extra).

A value-map policy scores every pixel of the observation under every transform of a
:class:`garmentfw.spatial.TransformSet` with one value map per encoder and primitive, weights
the encoders' maps, masks invalid actions and decodes the best (:func:`garmentfw.spatial.select_action`).
The pieces, each used by composition:

- :class:`ValueMapConfig`: the settings every such policy has (transform set, allowed
  primitives, exploration schedule, checkpoint, device);
- :class:`FactorizedUNet` and :class:`UNetPreset`: E encoders x P decoders in one grouped pass;
- :class:`ValueMapInputs`: observation or stored transition -> the network input under the
  transforms (masked RGB, height above the table, coordinate channels);
- :class:`ValueMapPolicy`: the policy (greedy or epsilon-greedy, no repeated no-op action);
- :class:`ValueMapFitter`: the learner step (each encoder's map of the executed primitive
  regresses its reward term at the chosen pixel).

See docs/baselines.md. Names load on first access (torch only then).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw.valuemaps.config import PRIMITIVE_NAMES as PRIMITIVE_NAMES
    from garmentfw.valuemaps.config import Target as Target
    from garmentfw.valuemaps.config import UNetPreset as UNetPreset
    from garmentfw.valuemaps.config import ValueMapConfig as ValueMapConfig
    from garmentfw.valuemaps.fitter import ValueMapFitter as ValueMapFitter
    from garmentfw.valuemaps.inputs import HEIGHT_SCALE_M as HEIGHT_SCALE_M
    from garmentfw.valuemaps.inputs import MissingTargetError as MissingTargetError
    from garmentfw.valuemaps.inputs import ValueMapInputs as ValueMapInputs
    from garmentfw.valuemaps.inputs import height_above_table as height_above_table
    from garmentfw.valuemaps.network import FactorizedUNet as FactorizedUNet
    from garmentfw.valuemaps.network import load_weights as load_weights
    from garmentfw.valuemaps.network import on_device as on_device
    from garmentfw.valuemaps.network import seeded as seeded
    from garmentfw.valuemaps.policy import ValueMapPolicy as ValueMapPolicy
    from garmentfw.valuemaps.policy import checkpoint_path as checkpoint_path
    from garmentfw.valuemaps.policy import resolve_device as resolve_device

_EXPORTS = {
    "PRIMITIVE_NAMES": "garmentfw.valuemaps.config",
    "Target": "garmentfw.valuemaps.config",
    "ValueMapConfig": "garmentfw.valuemaps.config",
    "FactorizedUNet": "garmentfw.valuemaps.network",
    "UNetPreset": "garmentfw.valuemaps.config",
    "load_weights": "garmentfw.valuemaps.network",
    "on_device": "garmentfw.valuemaps.network",
    "seeded": "garmentfw.valuemaps.network",
    "HEIGHT_SCALE_M": "garmentfw.valuemaps.inputs",
    "MissingTargetError": "garmentfw.valuemaps.inputs",
    "ValueMapInputs": "garmentfw.valuemaps.inputs",
    "height_above_table": "garmentfw.valuemaps.inputs",
    "ValueMapPolicy": "garmentfw.valuemaps.policy",
    "checkpoint_path": "garmentfw.valuemaps.policy",
    "resolve_device": "garmentfw.valuemaps.policy",
    "ValueMapFitter": "garmentfw.valuemaps.fitter",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
