"""Field-by-field comparison of core records (round-trip checks of recordings)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from garmentfw.types import Frame, Observation, PrimitiveAction, StepRecord

__all__ = ["step_differences"]


def _same(a: Any, b: Any) -> bool:
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, Mapping) or isinstance(b, Mapping):
        return (isinstance(a, Mapping) and isinstance(b, Mapping) and set(a) == set(b)
                and all(_same(a[k], b[k]) for k in a))
    if isinstance(a, np.ndarray | list | tuple) or isinstance(b, np.ndarray | list | tuple):
        x, y = np.asarray(a), np.asarray(b)
        return x.shape == y.shape and np.array_equal(x, y, equal_nan=x.dtype.kind == "f")
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
        return True
    return bool(a == b)


def _fields(prefix: str, pairs: Mapping[str, tuple[Any, Any]]) -> list[str]:
    return [f"{prefix}.{name}" for name, (a, b) in pairs.items() if not _same(a, b)]


def _observation(prefix: str, a: Observation, b: Observation) -> list[str]:
    out = _fields(prefix, {
        "rgb": (a.rgb, b.rgb), "depth": (a.depth, b.depth), "mask": (a.mask, b.mask),
        "camera.width": (a.camera.width, b.camera.width),
        "camera.height": (a.camera.height, b.camera.height),
        "camera.intrinsics": (a.camera.intrinsics, b.camera.intrinsics),
        "camera.world_from_camera": (a.camera.world_from_camera, b.camera.world_from_camera),
        "joint_positions": (dict(a.joint_positions), dict(b.joint_positions)),
        "sim_time_s": (a.sim_time_s, b.sim_time_s),
    })
    if (a.state is None) != (b.state is None):
        return [*out, f"{prefix}.state"]
    if a.state is not None and b.state is not None:
        out += _fields(f"{prefix}.state", {
            "particle_positions": (a.state.particle_positions, b.state.particle_positions),
            "keypoints": (dict(a.state.keypoints), dict(b.state.keypoints)),
            "particle_velocities": (a.state.particle_velocities, b.state.particle_velocities),
        })
    return out


def _action(a: PrimitiveAction, b: PrimitiveAction) -> list[str]:
    names = ("kind", "picks_world", "places_world", "picks_pixel", "places_pixel", "arms",
             "grasp_keypoints", "rotation_rad", "scale", "transform_index", "value", "value_map")
    out = _fields("action", {n: (getattr(a, n), getattr(b, n)) for n in names})
    return out + _fields("action", {"info": (dict(a.info), dict(b.info))})


def _frame(prefix: str, a: Frame, b: Frame) -> list[str]:
    return _fields(prefix, {
        "sim_time_s": (a.sim_time_s, b.sim_time_s),
        "particle_positions": (a.particle_positions, b.particle_positions),
        "gripper_positions": (dict(a.gripper_positions), dict(b.gripper_positions)),
        "joint_positions": (dict(a.joint_positions), dict(b.joint_positions)),
        "rgb": (a.rgb, b.rgb),
    })


def step_differences(a: StepRecord, b: StepRecord, *, wall_time: bool = True) -> list[str]:
    """Names of the fields where two steps differ (empty when equal; ``target`` is ignored)."""
    out = _fields("step", {
        "episode_id": (a.episode_id, b.episode_id), "index": (a.index, b.index),
        "metrics": (dict(a.metrics), dict(b.metrics)),
        "reward_terms": (dict(a.reward_terms), dict(b.reward_terms)),
        "reward": (a.reward, b.reward), "terminated": (a.terminated, b.terminated),
        "truncated": (a.truncated, b.truncated), "reachable": (a.reachable, b.reachable),
        "info": (dict(a.info), dict(b.info)),
    })
    if wall_time and not _same(a.wall_time_s, b.wall_time_s):
        out.append("step.wall_time_s")
    out += _observation("before", a.before, b.before) + _observation("after", a.after, b.after)
    out += _action(a.action, b.action)
    if len(a.frames) != len(b.frames):
        return [*out, f"frames ({len(a.frames)} != {len(b.frames)})"]
    for i, (fa, fb) in enumerate(zip(a.frames, b.frames, strict=True)):
        out += _frame(f"frames[{i}]", fa, fb)
    return out
