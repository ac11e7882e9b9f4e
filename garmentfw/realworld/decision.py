"""One decision of a recipe's policy on real RGB-D input.

The recipe (composed with its Hydra overrides as ``garmentfw run`` composes it) gives the
policy, the top-down view it was trained on (``sim.camera``: size, height above the table, field
of view, offset) and the arm layout (the recipe's simulator's :meth:`Simulator.arm_bases`, and
its per-arm reach maps when it offers them), so the spatial action masks are those of a
simulated run. The real images are warped to that view (:func:`warp_to_top_down`), and the
policy decides once on the resulting :class:`Observation` (no privileged state).
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from omegaconf import DictConfig

from garmentfw.camera import top_down_camera, world_to_pixel
from garmentfw.config import build
from garmentfw.config.recipes import DEFAULT_RECIPE, compose_recipe
from garmentfw.core import Policy, ReachMapSimulator, Simulator
from garmentfw.errors import ConfigError
from garmentfw.realworld.camerafile import RealCamera
from garmentfw.realworld.images import RealImages
from garmentfw.realworld.warp import TopDownView, WarpSettings, warp_to_top_down
from garmentfw.record import messages
from garmentfw.registry import ComponentKind
from garmentfw.types import ArmBase, CameraModel, Observation, PrimitiveAction

__all__ = ["CellLayout", "RealDecision", "action_record", "cell_layout", "decide",
           "load_recipe_policy", "target_camera"]


@dataclass(frozen=True, eq=False)
class CellLayout:
    """Where the policy's view and arms are: the recipe's top-down camera and its arms."""

    camera: CameraModel
    """The top-down camera the policy decides in."""
    arms: tuple[ArmBase, ...]
    """The arm bases and reach (:attr:`Observation.arms`)."""
    reach_maps: Mapping[str, np.ndarray]
    """Arm name -> (H, W) bool reach map of the top-down pixels (empty: reach discs)."""


@dataclass(frozen=True, eq=False)
class RealDecision:
    """What one decision on real input saw and chose."""

    camera: RealCamera
    """The real camera."""
    view: TopDownView
    """The real images warped to the top-down view."""
    observation: Observation
    """What the policy was given."""
    action: PrimitiveAction
    """What it chose (pixels of the top-down view, world points in metres)."""


_CAMERA_FIELDS = {"width": int, "height": int, "height_m": float, "fovy_rad": float}
"""The fields of a ``sim.camera`` node that :func:`garmentfw.camera.top_down_camera` takes."""


def target_camera(sim: Any) -> CameraModel:
    """The top-down camera of a recipe's ``sim`` node: its ``camera`` settings, else the defaults.

    The node's ``camera`` (as :class:`garmentfw_sapien_cloth.config.CameraConfig` has them):
    ``width``, ``height`` (pixels), ``height_m``, ``fovy_rad`` and ``offset_xy_m`` (metres).
    """
    node = sim.get("camera") if isinstance(sim, Mapping | DictConfig) else None
    if not isinstance(node, Mapping | DictConfig):
        return top_down_camera()
    given = {key: kind(node[key]) for key, kind in _CAMERA_FIELDS.items() if node.get(key) is not None}
    camera = top_down_camera(**given)  # the camera module's defaults for the fields not given
    offset = node.get("offset_xy_m") or (0.0, 0.0)
    pose = np.array(camera.world_from_camera)
    pose[:2, 3] = [float(offset[0]), float(offset[1])]
    return dataclasses.replace(camera, world_from_camera=pose)


def cell_layout(cfg: DictConfig) -> CellLayout:
    """The recipe's top-down camera and arms; builds (and closes) the recipe's simulator.

    A :class:`garmentfw.core.ReachMapSimulator` (SAPIEN: inverse kinematics at every grasp height)
    lends its maps when they are of the top-down camera's size; otherwise the masks use each
    arm's reach disc (:attr:`ArmBase.reach_m`).
    """
    camera = target_camera(cfg.sim)
    sim: Simulator = build(ComponentKind.SIMULATOR, cfg.sim)
    try:
        arms = tuple(sim.arm_bases())
        maps = dict(sim.reach_maps()) if isinstance(sim, ReachMapSimulator) else {}
    finally:
        sim.close()
    size = (camera.height, camera.width)
    maps = {name: np.asarray(m, bool) for name, m in maps.items() if np.shape(m) == size}
    return CellLayout(camera=camera, arms=arms, reach_maps=maps)


def load_recipe_policy(recipe: str = DEFAULT_RECIPE, overrides: Sequence[str] = ()
                       ) -> tuple[DictConfig, Policy]:
    """Compose the recipe with ``overrides`` and build its policy (as ``garmentfw run`` does)."""
    cfg = compose_recipe(recipe, overrides)
    policy: Policy = build(ComponentKind.POLICY, cfg.policy)
    return cfg, policy


def decide(policy: Policy, images: RealImages, camera: RealCamera, layout: CellLayout, *,
           seed: int = 0, settings: WarpSettings | None = None) -> RealDecision:
    """Warp the real images to the layout's top-down view and let the policy act once.

    Raises:
        ConfigError: No garment pixel lands in the top-down view, or the policy works on
            images of another size than the view.
        StopEpisode: The policy has no valid action (e.g. the garment is out of the arms' reach).

    """
    target = layout.camera
    transforms = getattr(policy, "transforms", None)
    size = getattr(transforms, "image_size", None)
    if size is not None and tuple(size) != (target.height, target.width):
        raise ConfigError(f"the policy decides on {size[0]} x {size[1]} images but the recipe's "
                          f"top-down camera (sim.camera) is {target.height} x {target.width}; "
                          "set sim.camera.width/height to the policy's size")
    view = warp_to_top_down(images.rgb, images.depth_m, images.mask, camera.model, target,
                            settings=settings)
    if not view.mask.any():
        raise ConfigError("no garment pixel lands in the policy's top-down view: the garment is "
                          "outside the table area the view covers, or world_from_camera is wrong "
                          "(check it: garmentfw act writes the warped view into the PNG)")
    observation = Observation(rgb=view.rgb, depth=view.depth, mask=view.mask, camera=target,
                              arms=layout.arms, reach_maps=dict(layout.reach_maps))
    policy.reset(seed=seed)
    action = policy.act(observation)
    return RealDecision(camera=camera, view=view, observation=observation, action=action)


def _points(decision: RealDecision, world: np.ndarray | None, pixels: np.ndarray | None,
            arms: Sequence[str]) -> list[dict[str, Any]] | None:
    if world is None:
        return None
    world = np.asarray(world, np.float64).reshape(-1, 3)
    image = decision.camera.project(world)
    top = (np.asarray(pixels, np.float64).reshape(-1, 2) if pixels is not None
           else _top_pixels(decision, world))
    return [{"arm": arms[i] if i < len(arms) else None,
             "world_m": [round(float(v), 4) for v in world[i]],
             "top_down_px": [round(float(v), 2) for v in top[i]],
             "image_px": [round(float(v), 2) for v in image[i]]} for i in range(len(world))]


def _top_pixels(decision: RealDecision, world: np.ndarray) -> np.ndarray:
    return world_to_pixel(decision.view.camera, world)


def _jsonable(value: Any) -> Any:
    """``value`` as plain JSON values (NumPy arrays as lists, NaN and infinity as null)."""
    return json.loads(messages.dumps(value))


def action_record(decision: RealDecision) -> dict[str, Any]:
    """The JSON object ``garmentfw act`` prints (docs/realworld.md lists its fields)."""
    action, view = decision.action, decision.view
    arms = tuple(action.arms)
    choice = action.choice
    record: dict[str, Any] = {
        "primitive": str(action.kind),
        "arms": list(arms),
        "picks": _points(decision, action.picks_world, action.picks_pixel, arms),
        "places": _points(decision, action.places_world, action.places_pixel, arms),
        "value": None if choice is None or choice.value is None else round(choice.value, 6),
        "transform": None if choice is None else {
            "index": choice.transform_index, "rotation_rad": round(choice.rotation_rad, 6),
            "scale": choice.scale},
        "top_down_camera": {"width": view.camera.width, "height": view.camera.height,
                            "height_m": round(float(view.camera.world_from_camera[2, 3]), 4)},
        "warp": {"garment_px": int(view.mask.sum()), "seen_px": int(view.seen.sum()),
                 "filled_px": int(view.filled.sum()), "bare_table_px": int(view.unseen.sum()),
                 "samples": view.samples},
        "info": _jsonable(action.info),
    }
    return record
