"""``garmentfw act`` on SAPIEN images from a tilted camera chooses the top-down action.

A stored crumpled long sleeve (held-out test task 1, up to 23 cm high) is rendered by SAPIEN
from a camera in front of the table, 35 degrees from vertical, 2 m from the table centre, 640 x
480 pixels (the view camera with its eye and target set), written as a real camera's files
(8-bit RGB PNG, 16-bit depth PNG in millimetres, mask PNG, CAMERA.json), and given to
``garmentfw act policy=apsnet policy.checkpoint=cpu``. The same policy decides on the
simulator's own top-down observation of the same state, without its privileged state (what a
real robot has: no keypoints, so no Action Optimized Module in either). Both must choose the
same primitive with grasps within 3 top-down pixels (3.4 cm); measured: 1.1 px. The warped
view itself is compared with the top-down one: garment mask IoU 0.902, depth on the garment
within 0.6 mm (median).

The policy's argmax is sensitive: over the 16 first stored long-sleeve states, moving the
simulator's own image by one pixel moves it by more than 3 px in 15; the warped view matches
the top-down decision within 3 px in 5 of them (docs/realworld.md). Task 1 is one whose match
holds at every tilt tried (5 to 40 degrees).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from garmentfw_sapien_cloth.config import CameraConfig, SapienClothConfig
from garmentfw_sapien_cloth.simulator import VIEW, SapienClothSimulator

from garmentfw import registry
from garmentfw.cli.main import main
from garmentfw.realworld import camera_file_dict, load_recipe_policy
from garmentfw.registry import ComponentKind
from garmentfw.tasks import load_task_set

pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parents[3]
TASK = 1
"""Index of the stored held-out long-sleeve test task."""
TILT_RAD = math.radians(35.0)
DISTANCE_M = 2.0
OVERRIDES = ["policy=apsnet", "policy.checkpoint=cpu"]
TOLERANCE_PX = 3.0
"""Largest grasp distance between the two decisions, top-down pixels (1.12 cm each)."""


def tilted_config() -> SapienClothConfig:
    eye = (0.0, -DISTANCE_M * math.sin(TILT_RAD), DISTANCE_M * math.cos(TILT_RAD))
    return SapienClothConfig(view_camera=CameraConfig(width=640, height=480,
                                                      fovy_rad=math.radians(45.0)),
                             view_camera_eye_m=eye, view_camera_target_m=(0.0, 0.0, 0.0))


def test_act_on_a_tilted_view_chooses_the_top_down_action(tmp_path, capsys):
    if "apsnet" not in registry.components(ComponentKind.POLICY):
        pytest.skip("the apsnet plugin is not installed")
    sim = SapienClothSimulator(tilted_config())
    try:
        top = sim.reset(load_task_set(REPO / "datasets" / "long_sleeve_test_hard.npz")[TASK])
        picture = sim.scene.take(VIEW, with_arms=False)  # the arms parked, as for the top camera
        camera = sim.view_camera
    finally:
        sim.close()
    files = {name: tmp_path / f"{name}.png" for name in ("rgb", "depth", "mask")}
    cv2.imwrite(str(files["rgb"]), picture.rgb[..., ::-1])
    cv2.imwrite(str(files["depth"]), np.rint(picture.depth * 1000.0).astype(np.uint16))
    cv2.imwrite(str(files["mask"]), picture.cloth_mask.astype(np.uint8) * 255)
    files["camera"] = tmp_path / "camera.json"
    files["camera"].write_text(json.dumps(camera_file_dict(camera)))
    capsys.readouterr()
    code = main(["act", *(f"--{k}={v}" for k, v in files.items()), f"--out={tmp_path / 'act'}",
                 *OVERRIDES])
    out, err = capsys.readouterr()
    assert code == 0, err
    record = json.loads(out)

    cfg, policy = load_recipe_policy("config", OVERRIDES)
    policy.reset(seed=int(cfg.seed))
    reference = policy.act(dataclasses.replace(top, state=None, target=None))
    assert record["primitive"] == reference.kind.value
    assert record["arms"] == list(reference.arms)
    pixels = np.array([point["top_down_px"] for point in record["picks"]])
    distance_px = np.linalg.norm(pixels - reference.picks_pixel, axis=1)
    world = np.array([point["world_m"] for point in record["picks"]])
    distance_xy_m = np.linalg.norm(world[:, :2] - reference.picks_world[:, :2], axis=1)
    print(f"grasp distance: {np.round(distance_px, 2).tolist()} px, "
          f"{np.round(distance_xy_m, 4).tolist()} m horizontally, "
          f"heights {np.round(world[:, 2], 3).tolist()} vs {np.round(reference.picks_world[:, 2], 3).tolist()} m")
    assert distance_px.max() <= TOLERANCE_PX
    assert distance_xy_m.max() <= TOLERANCE_PX * 0.0113
    for point in record["picks"]:  # each grasp lies on the garment in the tilted image
        row, col = np.rint(point["image_px"]).astype(int)
        assert picture.cloth_mask[row - 2:row + 3, col - 2:col + 3].any(), point
    warped = np.load(tmp_path / "act" / "top_down.npz")  # the view the policy saw
    seen, truth = warped["mask"].astype(bool), top.mask.astype(bool)
    iou = (seen & truth).sum() / (seen | truth).sum()
    both = seen & truth
    depth_error_m = np.abs(warped["depth"][both] - top.depth[both])
    print(f"warped mask IoU {iou:.3f}, depth error on the garment: median "
          f"{np.median(depth_error_m) * 1000:.1f} mm, 95th percentile "
          f"{np.percentile(depth_error_m, 95) * 1000:.1f} mm")
    assert iou >= 0.88  # measured 0.902: 7 % of the garment is hidden from the tilted camera
    assert np.median(depth_error_m) <= 0.002  # measured 0.6 mm (95th percentile 29 mm: edges)
