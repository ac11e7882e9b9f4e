"""``garmentfw spatial show``: picture a transform set with its action masks and a value map."""

from __future__ import annotations

import argparse
import math

import numpy as np

from garmentfw.errors import ConfigError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``spatial`` subcommand."""
    parser = subparsers.add_parser(
        "spatial",
        help="spatial action maps: show a transform set with its masks",
        description="Spatial action maps (rotation x scale transform sets, APS-Net's masks).",
    )
    sub = parser.add_subparsers(dest="spatial_command", metavar="ACTION")
    show = sub.add_parser(
        "show",
        help="write a PNG of an observation's transform set, masks and a value map",
        description="Render a garment template on the table, apply a transform set, and draw "
        "its spatial action masks and an illustrative (oracle) value map with the selected action.",
    )
    show.add_argument("--out", default="spatial.png", help="output PNG path (default spatial.png)")
    show.add_argument(
        "--transforms", default="standard",
        help="transform set: standard or one a plugin registers (apsnet, cloth_funnels, flingbot)"
    )
    show.add_argument("--category", default="long_sleeve", help="garment category")
    show.add_argument("--rotation-deg", type=float, default=25.0, help="garment rotation, degrees")
    show.add_argument(
        "--shift-m",
        type=float,
        nargs=2,
        default=(0.05, -0.03),
        metavar=("X", "Y"),
        help="garment shift, metres",
    )
    show.add_argument("--reach-m", type=float, default=0.85, help="arm reach radius, metres")
    show.add_argument("--detail", type=int, default=None, help="transform index shown in detail")
    show.set_defaults(func=_show)
    parser.set_defaults(func=lambda args: (parser.print_help(), 2)[1])


def _show(args: argparse.Namespace) -> int:
    from garmentfw.spatial import transform_set
    from garmentfw.spatial.demo import garment_observation
    from garmentfw.spatial.figure import spatial_figure
    from garmentfw.types import GarmentCategory

    try:
        category = GarmentCategory(args.category)
    except ValueError:
        known = ", ".join(c.value for c in GarmentCategory)
        raise ConfigError(f"unknown garment category '{args.category}'; known: {known}") from None
    transforms = transform_set(args.transforms)
    if args.detail is not None and not 0 <= args.detail < len(transforms):
        raise ConfigError(f"--detail must lie in 0..{len(transforms) - 1}")
    observation = garment_observation(
        category, rotation_rad=math.radians(args.rotation_deg), shift_m=tuple(args.shift_m)
    )
    action = spatial_figure(
        transforms, observation, args.out, detail_index=args.detail, reach_m=args.reach_m
    )
    pixels = np.asarray(action.picks_pixel).round(1).tolist()
    transform = action.choice.transform_index if action.choice is not None else None
    print(
        f"wrote {args.out}: {action.kind.value} at pixels {pixels} "
        f"(transform {transform}, AOM applied: {action.info.get('aom_applied', False)})"
    )
    return 0
