"""Config dataclasses of the built-in primitives (SI units; imports nothing heavy).

Defaults follow Cloth Funnels (real-stanford/cloth-funnels) where the APS-Net paper is silent;
each field says where its default comes from.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any

from garmentfw.types import ByValue
from garmentfw.validation import at_least, non_negative, positive, validate

__all__ = ["CarryConfig", "FlingConfig", "FoldStepConfig", "OnUnreachable", "PickPlaceConfig"]


class OnUnreachable(enum.StrEnum, metaclass=ByValue):
    """What a primitive does with an action whose gripper paths its arms cannot follow.

    The primitive asks the simulator before anything moves, when the simulator can tell
    (:class:`garmentfw.primitives.ReachabilityAware`). Whatever the mode, a simulator refuses a
    single grasp or move that its arm cannot follow with :class:`garmentfw.errors.UnreachableError`.
    """

    ERROR = "error"
    """Raise :class:`garmentfw.errors.UnreachableError` naming the arms, before anything moves."""
    FLAG = "flag"
    """Leave out what the arms cannot follow and report it with ``PrimitiveResult.reachable =
    False``: a pick-and-place or fold step does not move at all (the observation is unchanged);
    a fling whose path is out of reach does not move either, and one whose swing turns out to be
    out of reach after the stretch lays the cloth down where it hangs."""


@dataclass
class FlingConfig:
    """The dual-arm fling (APS-Net Eq. 11): lift, stretch, swing forward and back, lay down.

    The swing runs in the fling frame: centred at ``centre_xy_m``, the grasp line along world x
    (left arm at -x), forward along +y.
    """

    lift_height_m: float = field(default=0.7, metadata=positive("m"))
    """h_l: picker height of the lift and the swing, metres (Cloth Funnels: 0.7 m)."""
    centre_xy_m: tuple[float, float] = (0.0, 0.0)
    """Table point (x, y) the cloth is lifted above and flung over, metres."""
    max_width_m: float = field(default=0.5, metadata=positive("m"))
    """Largest distance between the pickers while stretching, metres (Cloth Funnels: 0.5 m)."""
    stretch_step_m: float = field(default=0.02, metadata=positive("m"))
    """Increase of the picker distance per stretch step, metres (Cloth Funnels: 0.02 m)."""
    hang_s: float = field(default=0.3, metadata=non_negative("s"))
    """Longest pause after the lift for the cloth to stop swinging, seconds (the grippers'
    load is read at its end)."""
    taut_tension_ratio: float = field(default=5.0, metadata=positive())
    """With gripper force sensors: the cloth is taut once the tension pulling the grippers
    together reaches this multiple of the load each one carries (dimensionless)."""
    taut_sag_m: float = field(default=0.03, metadata=positive("m"))
    """Without force sensors: the cloth is taut once its top edge between the pickers sags
    less than this (measured from privileged particle positions), metres."""
    forward_m: float | None = field(default=None, metadata=positive("m"))
    """f_m: forward swing distance, metres; None: ``amplitude_factor`` x the hanging length."""
    amplitude_factor: float = field(default=0.5, metadata=positive())
    """Swing amplitude as a fraction of the cloth's hanging length (Cloth Funnels: one half)."""
    backward_m: float | None = field(default=None, metadata=non_negative("m"))
    """b_m: backward swing offset from the forward point, metres; None: ``backward_factor`` x
    f_m."""
    backward_factor: float = field(default=1.72, metadata=non_negative())
    """b_m / f_m when ``backward_m`` is None: back to 0.9 x 0.8 = 0.72 amplitudes behind the
    centre, as Cloth Funnels' lowering target."""
    place_height_m: float = field(default=0.06, metadata=non_negative("m"))
    """h_p: picker height at the end of the lay-down, metres (Cloth Funnels: 0.06 m)."""
    lift_speed_m_s: float = field(default=0.8, metadata=positive("m/s"))
    """Picker speed while lifting and stretching, metres per second."""
    swing_speed_m_s: float = field(default=0.8, metadata=positive("m/s"))
    """Picker speed of the forward and backward swing, metres per second."""
    lay_speed_m_s: float = field(default=0.9, metadata=positive("m/s"))
    """Picker speed while laying the cloth down, metres per second."""
    settle_time_s: float = field(default=1.5, metadata=non_negative("s"))
    """Longest simulated settling after the release, seconds."""
    on_unreachable: OnUnreachable = OnUnreachable.FLAG
    """Reject or flag actions the arms cannot follow (when the simulator can tell)."""
    record_frames: bool = False
    """Keep the dense frames in ``PrimitiveResult.frames``."""

    def __post_init__(self) -> None:
        validate(self)


@dataclass
class CarryConfig:
    """Fields of the carrying primitives (pick-and-place, fold steps).

    Each picker picks, lifts, carries, lowers and releases; then the cloth settles. The
    defaults are Cloth Funnels' pick-and-place.
    """

    lift_height_m: float = field(default=0.25, metadata=positive("m"))
    """Lift above the highest pick or place point before the carry, metres (Cloth Funnels:
    0.25 m)."""
    place_offset_m: float = field(default=0.005, metadata=non_negative("m"))
    """Picker height above the place point at release, metres: 0.005 m sets the picked point
    down (the SAPIEN cloth rests 7.5 mm above what it lies on); Cloth Funnels releases 0.05 m
    above the grasp height (``place_offset_m=0.05, approach_m=0``)."""
    lift_speed_m_s: float = field(default=1.0, metadata=positive("m/s"))
    """Picker speed while lifting and lowering, metres per second."""
    move_speed_m_s: float = field(default=1.0, metadata=positive("m/s"))
    """Picker speed of the horizontal carry, metres per second."""
    approach_m: float = field(default=0.005, metadata=non_negative("m"))
    """The last stretch of the lowering, taken at ``approach_speed_m_s``, metres (0: none)."""
    approach_speed_m_s: float = field(default=0.025, metadata=positive("m/s"))
    """Picker speed of that approach, metres per second (0.2 s for 5 mm: the cloth around the
    held point comes to rest before the release)."""
    settle_time_s: float = field(default=1.0, metadata=non_negative("s"))
    """Longest simulated settling after the release, seconds."""
    arc_height_ratio: float = field(default=0.0, metadata=non_negative("1"))
    """Carry along an arc instead of at one height: the picker rises and falls on a half
    ellipse over its pick-to-place line whose height is this share of the carry distance
    (0.5: a half circle, the path a flap's edge takes when it turns about the fold line; at
    least ``lift_height_m`` high); 0: lift, carry straight at ``lift_height_m``, lower
    (dimensionless)."""
    arc_segments: int = field(default=8, metadata=at_least(2))
    """Straight segments of the arc (each one simulator move at ``move_speed_m_s``)."""
    on_unreachable: OnUnreachable = OnUnreachable.FLAG
    """Reject (``error``) or skip and flag (``flag``) actions the arms cannot follow, when the
    simulator can tell (:class:`OnUnreachable`)."""
    record_frames: bool = False
    """Keep the dense frames in ``PrimitiveResult.frames``."""

    def __post_init__(self) -> None:
        validate(self)


def _default(name: str, value: Any) -> Any:
    """A :class:`CarryConfig` field with another default (the same unit and range)."""
    return field(default=value, metadata=CarryConfig.__dataclass_fields__[name].metadata)


@dataclass
class PickPlaceConfig(CarryConfig):
    """Single-arm pick-and-place: pick, lift, move, lower, release (:class:`CarryConfig`)."""


@dataclass
class FoldStepConfig(CarryConfig):
    """One fold move of a folding heuristic: one or two pickers pick, lift, carry, place together.

    The :class:`CarryConfig` fields; the defaults below differ (a fold only needs to clear the
    cloth, and moves slowly so as not to drag the rest).
    """

    lift_height_m: float = _default("lift_height_m", 0.08)
    """Lift above the highest pick or place point, metres: 0.08 m clears the cloth, and the less
    cloth hangs below the picker the less piles up under it when it comes down."""
    place_offset_m: float = _default("place_offset_m", 0.02)
    """Picker height above the place points at release, metres."""
    lift_speed_m_s: float = _default("lift_speed_m_s", 0.5)
    """Picker speed while lifting and lowering, metres per second."""
    move_speed_m_s: float = _default("move_speed_m_s", 0.5)
    """Picker speed of the carry, metres per second (slow: the fold must not drag the rest)."""
    approach_m: float = _default("approach_m", 0.0)
    """The last stretch of the lowering taken slowly, metres (0: none)."""
