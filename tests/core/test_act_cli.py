"""``garmentfw act`` on synthetic real-camera files: the JSON it prints, and bad input.

The images are a synthetic table scene (:mod:`garmentfw.realworld.synthetic`) seen by a camera
35 degrees from vertical; the recipe uses the fake simulator (its arms) and the random policy,
so no SAPIEN or torch is needed. Every bad input fails in one line with exit code 2 and writes
nothing.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from garmentfw.camera import top_down_camera, world_to_pixel
from garmentfw.cli.main import main
from garmentfw.realworld import Box, Disc, TableScene, camera_file_dict, look_at_camera, render_scene

FAKE = ["sim=fake", "policy=random"]
EYE = (0.0, -2.0 * math.sin(math.radians(35.0)), 2.0 * math.cos(math.radians(35.0)))
CAMERA = look_at_camera(EYE, (0.0, 0.0, 0.0))
GARMENT = TableScene(discs=(Disc((0.05, 0.0), 0.15),), boxes=(Box((-0.1, -0.05), (0.05, 0.05), 0.04),))


def write_inputs(folder: Path, scene: TableScene = GARMENT) -> dict[str, Path]:
    """rgb.png, depth.png (16-bit mm), mask.png and camera.json of ``scene`` in ``folder``."""
    rgb, depth, mask = render_scene(CAMERA, scene)
    paths = {name: folder / f"{name}.png" for name in ("rgb", "depth", "mask")}
    cv2.imwrite(str(paths["rgb"]), rgb[..., ::-1])
    cv2.imwrite(str(paths["depth"]), np.rint(depth * 1000.0).astype(np.uint16))
    cv2.imwrite(str(paths["mask"]), mask.astype(np.uint8) * 255)
    paths["camera"] = folder / "camera.json"
    paths["camera"].write_text(json.dumps(camera_file_dict(CAMERA), indent=1))
    return paths


def arguments(paths: dict[str, Path]) -> list[str]:
    return ["act", *(f"--{k}={v}" for k, v in paths.items())]


@pytest.fixture
def act(tmp_path, monkeypatch, capsys):
    """Run ``garmentfw act ARGS`` in-process from ``tmp_path``: (exit code, stdout, stderr lines)."""
    monkeypatch.delenv("GARMENTFW_RECIPES", raising=False)
    monkeypatch.chdir(tmp_path)

    def run(*args: str) -> tuple[int, str, list[str]]:
        capsys.readouterr()
        code = main(list(args))
        captured = capsys.readouterr()
        return code, captured.out, captured.err.strip().splitlines()

    return run


def test_act_prints_the_action_in_world_and_both_images_and_writes_its_files(tmp_path, act):
    paths = write_inputs(tmp_path)
    out = tmp_path / "act"
    code, stdout, err = act(*arguments(paths), f"--out={out}", *FAKE)
    assert code == 0, err
    record = json.loads(stdout)
    assert json.loads((out / "action.json").read_text()) == record
    assert record["primitive"] in ("fling", "pick_place") and record["png"] == str(out / "value_map.png")
    assert cv2.imread(record["png"]).shape[2] == 3
    top = top_down_camera()
    mask = cv2.imread(str(paths["mask"]), cv2.IMREAD_UNCHANGED) > 0
    for point in record["picks"] + (record["places"] or []):
        world = np.array(point["world_m"])
        assert point["arm"] in ("left", "right") and abs(world[0]) < 0.8 and abs(world[1]) < 0.8
        np.testing.assert_allclose(point["image_px"], world_to_pixel(CAMERA, world), atol=0.05)
        np.testing.assert_allclose(point["top_down_px"], world_to_pixel(top, world), atol=0.05)
    for point in record["picks"]:  # the grasps lie on the garment in the camera's own image
        row, col = np.rint(point["image_px"]).astype(int)
        assert mask[row - 2:row + 3, col - 2:col + 3].any()
    warp = record["warp"]
    with np.load(out / "top_down.npz") as view:
        assert view["mask"].shape == (128, 128) and int(view["mask"].sum()) == warp["garment_px"]
    assert warp["seen_px"] + warp["filled_px"] + warp["bare_table_px"] == 128 * 128


def _edit_camera(paths: dict[str, Path], change) -> None:
    data = json.loads(paths["camera"].read_text())
    change(data)
    paths["camera"].write_text(json.dumps(data))


def _missing_rgb(paths):
    paths["rgb"].unlink()


def _small_mask(paths):
    mask = cv2.imread(str(paths["mask"]), cv2.IMREAD_UNCHANGED)
    cv2.imwrite(str(paths["mask"]), cv2.resize(mask, (320, 240), interpolation=cv2.INTER_NEAREST))


def _empty_mask(paths):
    cv2.imwrite(str(paths["mask"]), np.zeros((480, 640), np.uint8))


def _byte_depth(paths):
    cv2.imwrite(str(paths["depth"]), np.full((480, 640), 200, np.uint8))


def _not_json(paths):
    paths["camera"].write_text('{"width": 640, "height": 480,')


def _no_intrinsics(paths):
    _edit_camera(paths, lambda data: data.pop("intrinsics"))


def _unknown_key(paths):
    _edit_camera(paths, lambda data: data.update(depth_scale=0.001))


def _sheared_pose(paths):
    _edit_camera(paths, lambda data: data["world_from_camera"][0].__setitem__(1, 0.5))


def _inverted_pose(paths):
    _edit_camera(paths, lambda data: data.update(
        world_from_camera=np.linalg.inv(np.asarray(data["world_from_camera"])).tolist()))


def _garment_off_the_view(paths):  # seen by the camera, outside the 1.44 m the top-down view spans
    write_inputs(paths["rgb"].parent, TableScene(discs=(Disc((0.95, 0.0), 0.1),)))


@pytest.mark.parametrize(("spoil", "overrides", "expected"), [
    (_missing_rgb, FAKE, "rgb.png not found"),
    (_small_mask, FAKE, "is 320 x 240 pixels but the camera file says 640 x 480"),
    (_empty_mask, FAKE, "is empty: no garment pixel"),
    (_byte_depth, FAKE, "8-bit depth image is too coarse"),
    (_not_json, FAKE, "is not valid JSON"),
    (_no_intrinsics, FAKE, "lacks 'intrinsics'"),
    (_unknown_key, FAKE, "unknown key 'depth_scale'; known keys:"),
    (_sheared_pose, FAKE, "world_from_camera is not a rigid transform"),
    (_inverted_pose, FAKE, "does not put the table at z = 0"),
    (_garment_off_the_view, FAKE, "no garment pixel lands in the policy's top-down view"),
    (None, ["sim=fake", "policy=no_such_policy"], "unknown policy 'no_such_policy'"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, act, spoil, overrides, expected):
    paths = write_inputs(tmp_path)
    if spoil is not None:
        spoil(paths)
    for where in ("--out=act", "--png=picture/act.png"):
        code, stdout, err = act(*arguments(paths), where, *overrides)
        assert code == 2 and stdout == ""
        assert len(err) == 1 and expected in err[0] and err[0].startswith("garmentfw: error: "), err
        assert not (tmp_path / "act").exists() and not (tmp_path / "picture").exists()


def test_a_png_path_that_is_not_a_png_is_refused_before_anything_is_read(tmp_path, act):
    code, _stdout, err = act("act", "--rgb=a", "--depth=b", "--mask=c", "--camera=d", "--png=x.jpg")
    assert code == 2 and len(err) == 1 and "--png x.jpg must end in .png" in err[0]
