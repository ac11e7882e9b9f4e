"""The settings every value-map policy shares (a plain dataclass; light import, no torch)."""

from __future__ import annotations

import enum
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from garmentfw.errors import ConfigError
from garmentfw.learning import EpsilonSchedule
from garmentfw.learning.heldout import Calibration
from garmentfw.spatial import STANDARD, known_set
from garmentfw.types import ByValue, FlingAssignments, PrimitiveKind
from garmentfw.validation import at_least, between, positive, validate

__all__ = ["PRIMITIVE_NAMES", "Runtime", "Target", "UNetPreset", "ValueMapConfig", "check_choice"]

PRIMITIVE_NAMES = {"fling": PrimitiveKind.FLING, "pick_place": PrimitiveKind.PICK_PLACE}
"""Names of the primitives a value-map policy can choose (``policy.primitives``)."""
class Target(enum.StrEnum, metaclass=ByValue):
    """What the executed primitive's maps regress (:class:`garmentfw.valuemaps.ValueMapFitter`)."""

    PER_ENCODER = "per_encoder"
    """Each encoder's map regresses its own reward term (the loss is the mean over encoders)."""
    WEIGHTED = "weighted"
    """The weighted sum of the maps regresses the weighted sum of the terms (the weights act in
    training, not only at decision time)."""


class Runtime(enum.StrEnum, metaclass=ByValue):
    """Which runtime evaluates a value-map policy's network at decision time."""

    TORCH = "torch"
    """Eager torch on the policy's device."""
    ONNXRUNTIME = "onnxruntime"
    """ONNX Runtime's CPU execution provider (:mod:`garmentfw.valuemaps.runtime`); on a
    CUDA device the policy uses torch."""


@dataclass(frozen=True)
class UNetPreset:
    """Shape of a factorized UNet (:class:`garmentfw.valuemaps.FactorizedUNet`)."""

    widths: tuple[int, ...]
    """Channels per encoder at each UNet level, from the stem down (>= 2 levels)."""
    stem_stride: int
    """Downsampling of the first convolution (1: full resolution; 4: the value maps are
    computed at a quarter of the resolution and upsampled bilinearly)."""


def check_choice(key: str, value: str, choices: Iterable[str]) -> None:
    """Raise a one-line :class:`ConfigError` when ``value`` of ``policy.<key>`` is not a choice."""
    known = list(choices)
    if value not in known:
        raise ConfigError(f"policy.{key} = {value!r} is unknown; choose one of {known}")


@dataclass
class ValueMapConfig:
    """Policy and learner settings common to the value-map methods (each method adds its own).

    Made when the recipe is composed: an unknown transform set and a checkpoint that is
    missing, unreadable or of another network fail then, in one line
    (:func:`garmentfw.valuemaps.checkpoints.check_checkpoint`).
    """

    SHIPPED: ClassVar[Path | None] = None
    """Folder of the checkpoints the method's package ships (``policy.checkpoint=cpu``)."""
    ARCHITECTURE: ClassVar[tuple[str, ...]] = ()
    """Fields that shape the network: a checkpoint trained with other values cannot load."""

    transforms: str = STANDARD.name
    """Transform set name (:func:`garmentfw.spatial.known_sets`)."""
    primitives: tuple[str, ...] = ("fling", "pick_place")
    """Primitives the policy may choose (``fling``, ``pick_place``); the others are masked out
    and their recorded transitions are not trained on."""
    fling_assignments: FlingAssignments = FlingAssignments.BOTH
    """Fling workspace mask (:class:`~garmentfw.types.FlingAssignments`): ``both`` arm assignments (the union) or ``ordered``."""
    epsilon_start: float = field(default=EpsilonSchedule.start, metadata=between(0, 1))
    """Exploration rate at step 0 (epsilon-greedy over the primitive choice)."""
    epsilon_half_life_steps: float = field(default=EpsilonSchedule.half_life_steps,
                                           metadata=positive("steps"))
    """Environment steps over which epsilon halves."""
    epsilon_floor: float = field(default=EpsilonSchedule.floor, metadata=between(0, 1))
    """Lowest exploration rate."""
    explore: bool = False
    """Explore (training rollouts); evaluation acts greedily."""
    checkpoint: str | None = None
    """Checkpoint folder to load the network weights from (``garmentfw train`` writes
    ``<run_dir>/checkpoints/final``), or the name of one the plugin ships (``cpu``)."""
    device: str = "auto"
    """Torch device: ``auto`` (CUDA when present), ``cpu`` or ``cuda``."""
    threads: int = field(default=0, metadata=at_least(0))
    """Torch (and ONNX Runtime) intra-op threads on the CPU (0: torch's default)."""
    runtime: Runtime = Runtime.ONNXRUNTIME
    """Runtime of the network at decision time (``torch`` or ``onnxruntime``); the learner
    always trains in torch, and both give the same actions (``garmentfw bench runtime``)."""
    init_seed: int = 0
    """Seed of the network's initial weights."""
    learning_rate: float = field(default=1e-3, metadata=positive("1"))
    """Adam learning rate."""
    calibrate_heads: Calibration = Calibration.OFF
    """Weight each encoder's map at decision time by how much its predictions are worth on the
    training run's held-out transitions, times its configured weight, so that a map that
    predicts nothing does not decide: ``slope`` (the lower bound of the least-squares slope of
    the targets on the predictions) or ``explained`` (the share of the targets' variance the
    head explains), each in [0, 1] (:func:`garmentfw.learning.heldout.head_scales`). ``off``
    (the papers): the configured weights alone. Checkpoints without factors decide as with
    ``off``."""

    def __post_init__(self) -> None:
        validate(self)
        unknown = [p for p in self.primitives if p not in PRIMITIVE_NAMES]
        if unknown or not self.primitives:
            raise ConfigError(f"policy.primitives = {list(self.primitives)}: choose one or both of "
                              f"{list(PRIMITIVE_NAMES)}")
        try:
            self.runtime = Runtime[str(self.runtime)]
        except ValueError:
            raise ConfigError(f"policy.runtime = {self.runtime!r}; use "
                              f"{' or '.join(r.value for r in Runtime)}") from None
        if self.device not in ("auto", "cpu", "cuda"):
            raise ConfigError(f"policy.device = {self.device!r}; use auto, cpu or cuda")
        try:
            self.calibrate_heads = Calibration[str(self.calibrate_heads)]
        except ValueError:
            raise ConfigError(f"policy.calibrate_heads = {self.calibrate_heads!r}; use "
                              f"{', '.join(c.value for c in Calibration)}") from None
        known_set(self.transforms, "policy.transforms")
        if self.checkpoint:
            from garmentfw.valuemaps.checkpoints import check_checkpoint

            check_checkpoint(self)

    @property
    def allowed_kinds(self) -> tuple[PrimitiveKind, ...]:
        """The primitives the policy may choose, in :data:`PRIMITIVE_NAMES` order."""
        return tuple(kind for name, kind in PRIMITIVE_NAMES.items() if name in self.primitives)
