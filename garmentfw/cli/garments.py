"""``garmentfw garments show [--out PNG]``: gallery of the garment templates."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``garments`` subcommand."""
    parser = subparsers.add_parser("garments", help="garment templates (gallery)")
    sub = parser.add_subparsers(dest="garments_command", required=True)
    show = sub.add_parser("show", help="write a PNG gallery of the five garment types")
    show.add_argument("--out", default="garments.png", help="output PNG path")
    show.add_argument("--resolution", type=float, default=0.02, help="mesh resolution, metres")
    show.set_defaults(func=_show)


def _show(args: argparse.Namespace) -> int:
    from garmentfw.garments.gallery import render_gallery

    path = render_gallery(args.out, resolution_m=args.resolution)
    print(f"wrote {path}")
    return 0
