"""Registration of this package's components: the simulator and its benchmarks (lazy).

The one ``garmentfw`` entry point of the distribution; nothing heavy is imported here.
"""

from __future__ import annotations

from garmentfw.hooks import hookimpl
from garmentfw.registry import ComponentFactory
from garmentfw_sapien_cloth.config import SapienClothConfig


@hookimpl
def garmentfw_register_simulators() -> dict[str, ComponentFactory]:
    """The SAPIEN dual-UR5 cloth simulator."""
    return {
        "sapien_cloth": ComponentFactory(
            target="garmentfw_sapien_cloth.simulator:SapienClothSimulator",
            config=SapienClothConfig,
            summary="SAPIEN 3 dual-UR5 table, XPBD cloth, RGB-D top-down camera",
        )
    }


@hookimpl
def garmentfw_register_benchmarks() -> dict[str, ComponentFactory]:
    """``garmentfw bench sim``, ``unfold``, ``cloth``, ``soak``, ``repeat`` and ``fold`` (the ``bench`` package)."""
    return {
        "sim": ComponentFactory(
            target="garmentfw_sapien_cloth.bench.sim:main",
            summary="wall seconds of one fling and one pick-and-place, ms per observation",
        ),
        "unfold": ComponentFactory(
            target="garmentfw_sapien_cloth.bench.unfold:main",
            summary="coverage after the privileged shoulder fling (stored hard and easy tasks)",
        ),
        "cloth": ComponentFactory(
            target="garmentfw_sapien_cloth.bench.cloth:main",
            summary="cloth substeps/s vs Newton XPBD (CPU, self-collision); --fidelity vs VBD",
        ),
        "soak": ComponentFactory(
            target="garmentfw_sapien_cloth.bench.soak:main",
            summary="N random valid primitives over every garment category: divergences named",
        ),
        "repeat": ComponentFactory(
            target="garmentfw_sapien_cloth.bench.repeat:main",
            summary="the same fling repeated with mm-jittered grasps: the reward's share no state predicts",
        ),
        "fold": ComponentFactory(
            target="garmentfw_sapien_cloth.bench.fold:main",
            summary="flat garments folded with ground-truth keypoints against their ideal fold",
        ),
    }
