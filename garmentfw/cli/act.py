"""``garmentfw act --rgb RGB --depth DEPTH --mask MASK --camera CAMERA.json KEY=VALUE ...``.

One decision of a recipe's policy on a real RGB-D camera's images (docs/realworld.md): the
images are warped to the policy's top-down view through their depth, the policy acts once, and
the action is printed as JSON (world points in metres, pixels of the top-down view and of the
camera image). A PNG of the value map over the view is written (``--png``, or into ``--out``
with ``action.json`` and the warped view). Every input is checked first; bad input fails in
one line and writes nothing.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import tempfile
from pathlib import Path

from garmentfw.errors import ConfigError
from garmentfw.validation import check_output_dir

DEFAULT_PNG = Path("act.png")
"""Where the picture goes when neither ``--out`` nor ``--png`` is given."""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``act`` subcommand."""
    parser = subparsers.add_parser(
        "act",
        help="one decision on a real RGB-D image (--rgb --depth --mask --camera CAMERA.json)",
        description="Warp a real camera's colour, depth and garment mask to the policy's "
        "top-down view (the camera's intrinsics and pose in CAMERA.json), let the recipe's "
        "policy choose one action, print it as JSON (world frame, metres; top-down and "
        "camera-image pixels) and write a PNG of its value map. Example: garmentfw act "
        "--rgb rgb.png --depth depth.png --mask mask.png --camera camera.json policy=apsnet "
        "policy.checkpoint=cpu --out act/. See docs/realworld.md.",
    )
    parser.add_argument("--rgb", required=True, type=Path, help="8-bit colour image (PNG)")
    parser.add_argument("--depth", required=True, type=Path,
                        help="z-depth aligned to the colour image: 16-bit PNG (millimetres) or "
                        "float32 TIFF / .npy (metres); units per CAMERA.json's depth_unit_m")
    parser.add_argument("--mask", required=True, type=Path,
                        help="garment segmentation image (non-zero = garment)")
    parser.add_argument("--camera", required=True, type=Path,
                        help="CAMERA.json: width, height, intrinsics 3x3, world_from_camera 4x4 (m)")
    parser.add_argument("--recipe", default="config",
                        help="whole recipe to start from: a name (see `garmentfw recipes`) or a .yaml path")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--out", type=Path, metavar="DIR",
                       help="write action.json, value_map.png and top_down.npz into DIR")
    where.add_argument("--png", type=Path, metavar="PATH",
                       help=f"write the value-map picture here (default {DEFAULT_PNG})")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides KEY=VALUE (policy=apsnet ...)")
    parser.set_defaults(func=_act)


def _outputs(args: argparse.Namespace) -> tuple[Path, Path | None, Path | None]:
    """(png, action.json or None, top_down.npz or None), checked writable; creates nothing."""
    if args.out is not None:
        check_output_dir(args.out, what="the output folder --out", hint="choose another --out DIR")
        return args.out / "value_map.png", args.out / "action.json", args.out / "top_down.npz"
    png = args.png or DEFAULT_PNG
    if png.suffix.lower() != ".png":
        raise ConfigError(f"--png {png} must end in .png")
    if png.is_dir():
        raise ConfigError(f"--png {png} is a folder; give a file name (or use --out DIR)")
    check_output_dir(png.parent, what="the folder of --png",
                     hint="choose another --png PATH")
    return png, None, None


def _act(args: argparse.Namespace) -> int:
    png, json_path, npz_path = _outputs(args)
    from garmentfw.realworld import (
        action_record,
        cell_layout,
        decide,
        decision_figure,
        load_camera_file,
        load_recipe_policy,
        read_images,
    )

    camera = load_camera_file(args.camera)
    images = read_images(args.rgb, args.depth, args.mask, camera)
    cfg, policy = load_recipe_policy(args.recipe, list(args.overrides))
    decision = decide(policy, images, camera, cell_layout(cfg), seed=int(cfg.seed))
    record = action_record(decision)
    record["png"] = str(png)
    if json_path is not None:
        record["json"] = str(json_path)
    text = json.dumps(record, indent=2)
    picture = io.BytesIO()
    decision_figure(decision, images, picture)
    files = {png: picture.getvalue()}
    if json_path is not None and npz_path is not None:
        files[json_path] = (text + "\n").encode()
        arrays = io.BytesIO()
        import numpy as np

        view = decision.view
        np.savez_compressed(arrays, rgb=view.rgb, depth=view.depth, mask=view.mask, seen=view.seen,
                            filled=view.filled, intrinsics=view.camera.intrinsics,
                            world_from_camera=view.camera.world_from_camera)
        files[npz_path] = arrays.getvalue()
    _write_all(files)
    print(text)
    return 0


def _write_all(files: dict[Path, bytes]) -> None:
    """Write every file through a temporary sibling, then move them all into place."""
    staged: list[tuple[str, Path]] = []
    try:
        for path, data in files.items():
            path.parent.mkdir(parents=True, exist_ok=True)
            handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
            staged.append((temporary, path))
            with os.fdopen(handle, "wb") as stream:
                stream.write(data)
        for temporary, path in staged:
            os.replace(temporary, path)
    except OSError as error:
        for temporary, _path in staged:
            Path(temporary).unlink(missing_ok=True)
        raise ConfigError(f"cannot write the output ({error.strerror or error}); choose another "
                          "--out or --png") from None
