"""APS-Net's settings: one dataclass, the paper's values as defaults (light import, no torch).

The network sizes are presets (:data:`PRESETS`): ``paper`` is a UNet of the size of Cloth
Funnels' factorized network at full resolution, ``cpu`` a strided, narrow one that decides in
well under a second on two CPU cores (measured by ``garmentfw bench policy``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from garmentfw.errors import ConfigError
from garmentfw.rewards.config import CIKRewardConfig
from garmentfw.spatial import AOM_THRESHOLD_PX, STANDARD, TransformSet
from garmentfw.validation import between, non_negative
from garmentfw.valuemaps.config import Target, UNetPreset, ValueMapConfig, check_choice

__all__ = ["ENCODERS", "PRESETS", "REGRESS", "TRANSFORMS", "APSNetConfig"]

ENCODERS = ("coverage", "iou", "keypoint")
"""The three encoders in network order; each predicts the change of its own reward term
(``delta_r_c``, ``delta_r_i``, ``delta_r_k`` of :class:`garmentfw.rewards.CIKReward`)."""


REGRESS = ("delta", "after")
"""What the heads regress (``APSNetConfig.regress``)."""

PRESETS: dict[str, UNetPreset] = {
    "paper": UNetPreset(widths=(32, 64, 128, 256, 256), stem_stride=1),
    "cpu": UNetPreset(widths=(12, 24, 48, 64), stem_stride=4),
}
"""Network presets by name."""

TRANSFORMS: TransformSet = dataclasses.replace(STANDARD, name="apsnet")
"""APS-Net's transform set (``policy.transforms=apsnet``): the core's standard one, 16 rotations
over 360 deg x scales {0.75, 1, 1.5, 2, 2.5}; flings use the 9 rotations in [-90, 90] deg."""


@dataclass
class APSNetConfig(ValueMapConfig):
    """APS-Net policy and learner settings (shared/seed, sections 3-4, Appendices A-B).

    The common fields (transform set, ``primitives``, exploration, checkpoint, device, learning
    rate) are :class:`garmentfw.valuemaps.ValueMapConfig`'s; ``primitives=[pick_place]`` is the
    paper's p&p baseline and ``primitives=[fling]`` its S-fling.
    """

    SHIPPED: ClassVar[Path | None] = Path(__file__).resolve().parent / "checkpoints"
    ARCHITECTURE: ClassVar[tuple[str, ...]] = ("preset", "coordinate_channels", "target_channel",
                                               "iou_reward", "keypoint_reward")

    transforms: str = TRANSFORMS.name
    """Transform set (:data:`TRANSFORMS`)."""
    preset: str = "cpu"
    """Network preset: ``cpu`` or ``paper`` (:data:`PRESETS`)."""
    coordinate_channels: bool = False
    """Append two channels of normalised (row, col) to the masked RGB-D input (CoordConv)."""
    target_channel: bool = False
    """Add the goal pose's mask (the canonical flat garment as the camera sees it) as an input
    channel, warped with the image by each transform: without it the rotated input shows no
    world orientation, which the IoU and keypoint terms measure against the goal."""
    alpha: float = field(default=CIKRewardConfig.alpha, metadata=between(0, 1))
    """Weight of the coverage encoder's map in a primitive's value (the paper: 0.2)."""
    beta: float = field(default=CIKRewardConfig.beta, metadata=between(0, 1))
    """Weight of the IoU encoder's map (the paper: 0.4); the keypoint encoder gets
    ``1 - alpha - beta``."""
    keypoint_reward: bool = True
    """Use the keypoint encoder (False: the ablation w/o KPR; its weight moves to the others
    in proportion)."""
    iou_reward: bool = True
    """Use the IoU encoder (False: the ablation w/o IoU reward)."""
    target: Target = Target.PER_ENCODER
    """``per_encoder``: each encoder's head of the executed primitive regresses its own reward
    change (delta R_C, delta R_I, delta R_K); ``weighted``: the weighted value regresses
    delta R_CIK, as the paper's Eq. in Appendix A writes it."""
    regress: str = "delta"
    """What each head regresses: ``delta``, the change of its term over the action (the paper's
    delta R); ``after``, the term's value after the action (r_c, r_i, r_k). Both rank the
    actions of one decision alike (the value before is the same for all); ``after`` does not
    ask the network for the state before, whose world pose the rotated input may not show."""
    aom: bool = True
    """Snap predicted fling grasps to the shoulder keypoints when both are within
    ``aom_threshold_px`` (the Action Optimized Module)."""
    aom_threshold_px: float = field(default=AOM_THRESHOLD_PX, metadata=non_negative("px"))
    """AOM ``delta``, pixels of the observation image (the paper: 5)."""
    keypoint_source: str = "privileged"
    """Where the AOM's shoulders come from: ``privileged`` (the simulator's keypoints) or the
    name of a registered keypoint detector (``deeplab``), run on each observation."""
    keypoint_checkpoint: str | None = "cpu"
    """The detector's checkpoint (its ``checkpoint`` field) when ``keypoint_source`` names one."""

    def __post_init__(self) -> None:
        super().__post_init__()
        check_choice("preset", self.preset, PRESETS)
        check_choice("regress", self.regress, REGRESS)
        if self.alpha + self.beta > 1.0:
            raise ConfigError(f"policy.alpha + policy.beta = {self.alpha + self.beta} must be <= 1")
        if not any(self.encoder_weights()):
            raise ConfigError("every encoder has weight 0: set alpha or enable a reward")

    @property
    def network(self) -> UNetPreset:
        """The network preset."""
        return PRESETS[self.preset]

    @property
    def in_channels(self) -> int:
        """Input channels: masked RGB, masked height above the table (+ the goal, + 2 coordinates)."""
        return 4 + int(self.target_channel) + (2 if self.coordinate_channels else 0)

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
        """(encoder name, weight) of the encoders the network has.

        Coverage, and IoU and keypoint unless their reward is off (``iou_reward``,
        ``keypoint_reward``). An encoder's weight may be 0 (``alpha``, ``beta``): it is then in
        the network and its checkpoint but not in the value, a decision-time ablation of
        trained weights.
        """
        enabled = (True, self.iou_reward, self.keypoint_reward)
        return tuple((name, w) for name, w, on in zip(ENCODERS, self.encoder_weights(), enabled,
                                                      strict=True) if on)
