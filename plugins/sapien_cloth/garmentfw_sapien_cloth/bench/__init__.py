"""The plugin's benchmarks and figures, beside what they measure but never imported by it.

Registered by :mod:`garmentfw_sapien_cloth.plugin` (the ``benchmarks`` hook, one entry point
with the simulator):

- ``garmentfw bench sim`` (:mod:`.sim`): wall time of one fling and one pick-and-place, render
  time of an observation;
- ``garmentfw bench unfold`` (:mod:`.unfold`): what the privileged shoulder fling achieves on
  the stored test tasks, and the pick-and-place corner moves;
- ``garmentfw bench cloth`` (:mod:`.cloth`): the cloth solver's speed against Newton's XPBD
  (:mod:`.peer`) and, with ``--fidelity``, its reference scenarios against Newton's VBD
  (:mod:`.fidelity`);
- ``garmentfw bench soak`` (:mod:`.soak`): random primitives over every category, divergences
  named;
- ``garmentfw bench repeat`` (:mod:`.repeat`): one fling repeated with grasps moved by a few
  millimetres, the share of each reward term's variance that no state or action predicts;
- ``garmentfw bench fold`` (:mod:`.fold`): flat garments folded with ground-truth keypoints,
  scored against their ideal fold, the configured fold motion against a straight carry.

``python -m garmentfw_sapien_cloth.bench.figures OUT_DIR`` redraws the simulator figures of
``docs/``. The arrow runs one way: these modules import the simulator and the solver, which
import nothing from here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from garmentfw.lazy import lazy_exports

if TYPE_CHECKING:  # the exports, for type checkers (at run time they load on first access)
    from garmentfw_sapien_cloth.bench.peer import NewtonCloth as NewtonCloth
    from garmentfw_sapien_cloth.bench.peer import require_newton as require_newton
    from garmentfw_sapien_cloth.bench.sim import extreme_mask_points as extreme_mask_points
    from garmentfw_sapien_cloth.bench.sim import reachable_pick_place as reachable_pick_place
    from garmentfw_sapien_cloth.bench.unfold import corner_move_error as corner_move_error
    from garmentfw_sapien_cloth.bench.unfold import corner_moves as corner_moves

# Lazy: the helpers below are light, but Newton (peer) and the simulator load on first use.
_EXPORTS = {
    "extreme_mask_points": ".sim",
    "reachable_pick_place": ".sim",
    "corner_move_error": ".unfold",
    "corner_moves": ".unfold",
    "NewtonCloth": ".peer",
    "require_newton": ".peer",
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
