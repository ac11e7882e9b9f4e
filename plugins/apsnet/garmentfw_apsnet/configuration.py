"""APS-Net's settings: one dataclass, the paper's values as defaults (light import, no torch).

The network sizes are presets (:data:`PRESETS`): ``paper`` is a UNet of the size of Cloth
Funnels' factorized network at full resolution, ``cpu`` a strided, narrow one that decides in
well under a second on two CPU cores (measured by ``garmentfw bench policy``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from garmentfw.errors import ConfigError
from garmentfw.validation import at_least, between, non_negative, positive, validate

__all__ = ["ENCODERS", "PRESETS", "TARGETS", "APSNetConfig", "NetworkPreset"]

ENCODERS = ("coverage", "iou", "keypoint")
"""The three encoders in network order; each predicts the change of its own reward term
(``delta_r_c``, ``delta_r_i``, ``delta_r_k`` of :class:`garmentfw.rewards.CIKReward`)."""
TARGETS = ("per_encoder", "weighted")
"""What the executed primitive's heads regress (:attr:`APSNetConfig.target`)."""


@dataclass(frozen=True)
class NetworkPreset:
    """Shape of the factorized value network (three encoders, two decoders each)."""

    widths: tuple[int, ...]
    """Channels per encoder at each UNet level, from the stem down (>= 2 levels)."""
    stem_stride: int
    """Downsampling of the first convolution (1: full resolution; 4: the value maps are
    computed at a quarter of the resolution and upsampled bilinearly)."""


PRESETS: dict[str, NetworkPreset] = {
    "paper": NetworkPreset(widths=(32, 64, 128, 256, 256), stem_stride=1),
    "cpu": NetworkPreset(widths=(12, 24, 48, 64), stem_stride=4),
}
"""Network presets by name."""


@dataclass
class APSNetConfig:
    """APS-Net policy and learner settings (shared/seed, sections 3-4, Appendices A-B)."""

    preset: str = "cpu"
    """Network preset: ``cpu`` or ``paper`` (:data:`PRESETS`)."""
    coordinate_channels: bool = False
    """Append two channels of normalised (row, col) to the masked RGB-D input (CoordConv)."""
    alpha: float = field(default=0.2, metadata=between(0, 1))
    """Weight of the coverage encoder's map in a primitive's value (the paper: 0.2)."""
    beta: float = field(default=0.4, metadata=between(0, 1))
    """Weight of the IoU encoder's map (the paper: 0.4); the keypoint encoder gets
    ``1 - alpha - beta``."""
    keypoint_reward: bool = True
    """Use the keypoint encoder (False: the ablation w/o KPR; its weight moves to the others
    in proportion)."""
    iou_reward: bool = True
    """Use the IoU encoder (False: the ablation w/o IoU reward)."""
    target: str = "per_encoder"
    """``per_encoder``: each encoder's head of the executed primitive regresses its own reward
    change (delta R_C, delta R_I, delta R_K); ``weighted``: the weighted value regresses
    delta R_CIK, as the paper's Eq. in Appendix A writes it."""
    transforms: str = "apsnet"
    """Transform set preset (:data:`garmentfw.spatial.PRESETS`): 16 rotations x 5 scales."""
    fling_assignments: str = "both"
    """Fling workspace mask: ``both`` arm assignments (the paper's union) or ``ordered``."""
    aom: bool = True
    """Snap predicted fling grasps to the shoulder keypoints when both are within
    ``aom_threshold_px`` (the Action Optimized Module)."""
    aom_threshold_px: float = field(default=5.0, metadata=non_negative("px"))
    """AOM ``delta``, pixels of the observation image (the paper: 5)."""
    keypoint_source: str = "privileged"
    """Where the AOM's shoulders come from: ``privileged`` (the simulator's keypoints, until a
    keypoint detector is configured)."""
    epsilon_start: float = field(default=1.0, metadata=between(0, 1))
    """Exploration rate at step 0 (epsilon-greedy over the primitive choice)."""
    epsilon_half_life_steps: float = field(default=5000.0, metadata=positive("steps"))
    """Environment steps over which epsilon halves (the paper: 5,000)."""
    epsilon_floor: float = field(default=0.0, metadata=between(0, 1))
    """Lowest exploration rate."""
    explore: bool = False
    """Explore (training rollouts); evaluation acts greedily."""
    checkpoint: str | None = None
    """Checkpoint folder to load the network weights from (``garmentfw train`` writes
    ``<run_dir>/checkpoints/final``), or the name of a shipped one (``cpu``)."""
    device: str = "auto"
    """Torch device: ``auto`` (CUDA when present), ``cpu`` or ``cuda``."""
    threads: int = field(default=0, metadata=at_least(0))
    """Torch intra-op threads on the CPU (0: torch's default)."""
    init_seed: int = 0
    """Seed of the network's initial weights."""
    learning_rate: float = field(default=1e-3, metadata=positive("1"))
    """Adam learning rate (the paper: 1e-3)."""

    def __post_init__(self) -> None:
        validate(self)
        if self.preset not in PRESETS:
            raise ConfigError(f"policy.preset = {self.preset!r} is unknown; choose one of "
                              f"{sorted(PRESETS)}")
        if self.target not in TARGETS:
            raise ConfigError(f"policy.target = {self.target!r} is unknown; choose one of "
                              f"{list(TARGETS)}")
        if self.alpha + self.beta > 1.0:
            raise ConfigError(f"policy.alpha + policy.beta = {self.alpha + self.beta} must be <= 1")
        if self.keypoint_source != "privileged":
            raise ConfigError(f"policy.keypoint_source = {self.keypoint_source!r}: only "
                              "'privileged' exists until a keypoint detector is registered")
        if self.device not in ("auto", "cpu", "cuda"):
            raise ConfigError(f"policy.device = {self.device!r}; use auto, cpu or cuda")
        if not any(self.encoder_weights()):
            raise ConfigError("every encoder has weight 0: set alpha or enable a reward")

    @property
    def network(self) -> NetworkPreset:
        """The network preset."""
        return PRESETS[self.preset]

    @property
    def in_channels(self) -> int:
        """Input channels: masked RGB, masked height above the table (+ 2 coordinates)."""
        return 4 + (2 if self.coordinate_channels else 0)

    def encoder_weights(self) -> tuple[float, float, float]:
        """Weights of the (coverage, IoU, keypoint) maps in a primitive's value.

        ``alpha, beta, 1 - alpha - beta``; a disabled encoder's weight is shared out to the
        remaining ones in proportion (all to coverage when the others are 0).
        """
        weights = [self.alpha, self.beta if self.iou_reward else 0.0,
                   (1.0 - self.alpha - self.beta) if self.keypoint_reward else 0.0]
        total = sum(weights)
        if total <= 0.0:
            return (0.0, 0.0, 0.0)
        return (weights[0] / total, weights[1] / total, weights[2] / total)

    def active_encoders(self) -> tuple[tuple[str, float], ...]:
        """(encoder name, weight) of the encoders the network has: those of nonzero weight."""
        return tuple((name, w) for name, w in zip(ENCODERS, self.encoder_weights(), strict=True)
                     if w > 0.0)
