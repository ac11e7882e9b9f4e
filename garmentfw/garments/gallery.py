"""A PNG gallery of the garment templates in their canonical pose, keypoints marked."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from garmentfw.garments.build import build_mesh, default_spec
from garmentfw.garments.mesh import FRONT

__all__ = ["render_gallery"]

ORDER = ("long_sleeve", "tshirt", "pants", "skirt", "towel")


def render_gallery(path: str | Path, *, categories: Sequence[str] = ORDER,
                   resolution_m: float = 0.02) -> Path:
    """Draw each category's default garment (front layer mesh, seams, keypoints) into a PNG.

    Args:
        path: Output PNG file.
        categories: Categories to draw, one panel each.
        resolution_m: Mesh resolution, metres.

    Returns:
        The written path.

    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(categories), figsize=(3.2 * len(categories), 3.6))
    for ax, category in zip(axes, categories, strict=True):
        mesh = build_mesh(default_spec(category, resolution_m=resolution_m))
        xy = mesh.rest_positions[:, :2]
        top = mesh.layer[mesh.triangles].max(axis=1) == FRONT
        tris = mesh.triangles[top] if top.any() else mesh.triangles
        ax.triplot(xy[:, 0], xy[:, 1], tris, color="0.75", lw=0.3)
        seam = mesh.layer == 2
        ax.plot(xy[seam, 0], xy[seam, 1], ".", ms=1.5, color="tab:blue", label="seam")
        for name, pos in mesh.keypoint_positions(mesh.rest_positions).items():
            ax.plot(xy[mesh.keypoints[name], 0], xy[mesh.keypoints[name], 1], ".", ms=2,
                    color="tab:red")
            ax.annotate(name.replace("_", " "), pos[:2], fontsize=6, ha="center",
                        xytext=(0, 6), textcoords="offset points")
        ax.set_title(f"{category}: {mesh.particle_count} particles\n"
                     f"{mesh.flat_area_m2:.3f} m$^2$", fontsize=8)
        ax.set_xlim(-0.72, 0.72)
        ax.set_ylim(-0.72, 0.72)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
    fig.suptitle("garmentfw garment templates (canonical flat pose, metres; +y = image top)",
                 fontsize=9)
    fig.tight_layout()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out
