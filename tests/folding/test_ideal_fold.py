"""The ideal fold: reflections of each step's flap, and a fold's score against it."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.folding import HeuristicFolderConfig
from garmentfw.folding.heuristics import PLANS
from garmentfw.folding.ideal import IOU_SUCCESS, creases, ideal_fold, score_fold
from garmentfw.garments import build_mesh, default_spec
from garmentfw.metrics import particle_symmetries, symmetric_alignment
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import GarmentCategory, PrimitiveAction, PrimitiveKind


def _steps(category: str, rest: np.ndarray, mesh) -> list[PrimitiveAction]:
    moves = PLANS[GarmentCategory(category)](mesh.keypoint_positions(rest), HeuristicFolderConfig())
    return [PrimitiveAction(kind=PrimitiveKind.FOLD_STEP, picks_world=p, places_world=q)
            for p, q, _ in moves]


def _step(picks, places) -> PrimitiveAction:
    return PrimitiveAction(kind=PrimitiveKind.FOLD_STEP, picks_world=np.array(picks, float),
                           places_world=np.array(places, float))


def test_a_fold_line_per_way_the_grasps_move():
    # both grasps move +x by 0.4 m: one line, x = 0.2 + the picks' x, flap on the picks' side
    (line,) = creases(_step([[-0.2, 0.1, 0], [-0.2, -0.1, 0]], [[0.2, 0.1, 0], [0.2, -0.1, 0]]))
    assert line.point_m == pytest.approx((0.0, 0.0)) and line.normal == pytest.approx((-1.0, 0.0))
    np.testing.assert_allclose(line.reflect(np.array([[-0.2, 0.3]])), [[0.2, 0.3]])
    assert line.flap(np.array([[-0.1, 0.0], [0.1, 0.0]])).tolist() == [True, False]
    # the sleeves fold in from both sides: a line each, the bisector of its pick and place
    left, right = creases(_step([[-0.5, 0, 0], [0.5, 0, 0]], [[-0.1, 0, 0], [0.1, 0, 0]]))
    assert left.point_m == pytest.approx((-0.3, 0.0)) and left.normal == pytest.approx((-1.0, 0.0))
    assert right.point_m == pytest.approx((0.3, 0.0)) and right.normal == pytest.approx((1.0, 0.0))


@pytest.mark.parametrize("category", ["long_sleeve", "pants", "skirt"])
def test_the_ideal_fold_halves_the_area_and_scores_itself_perfect(category):
    mesh = build_mesh(default_spec(category))
    rest = mesh.rest_positions.astype(np.float64)
    ideal = ideal_fold(rest, _steps(category, rest, mesh), thickness_m=mesh.layer_gap_m)
    area = np.ptp(ideal[:, 0]) * np.ptp(ideal[:, 1]) / (np.ptp(rest[:, 0]) * np.ptp(rest[:, 1]))
    assert 0.2 < area < 0.45  # two folds: about a quarter to a third of the flat extent
    assert ideal[:, 2].min() == pytest.approx(rest[:, 2].min())  # the bottom layer stays down
    # each fold lays its flap one layer above the cloth it lands on: 2 mesh layers -> 8
    assert ideal[:, 2].max() == pytest.approx(rest[:, 2].min() + 7 * mesh.layer_gap_m, abs=1e-6)
    camera = garment_observation(category).camera
    assert score_fold(ideal, ideal, rest, mesh.triangles, camera).distance_m == pytest.approx(0.0)
    # wherever it lies and however turned, and mirrored (a garment folded while face down)
    turn = np.array([[np.cos(0.7), -np.sin(0.7)], [np.sin(0.7), np.cos(0.7)]])
    moved = np.column_stack([ideal[:, :2] @ turn.T + [0.1, -0.05], ideal[:, 2]])
    mirrored = np.column_stack([-moved[:, 0], moved[:, 1:]])
    for state in (moved, mirrored):
        score = score_fold(state, ideal, rest, mesh.triangles, camera)
        assert score.distance_m < 1e-9 and score.iou == pytest.approx(1.0) and score.success
    flat = score_fold(rest, ideal, rest, mesh.triangles, camera)  # not folded at all
    assert flat.iou < 0.5 < IOU_SUCCESS and flat.distance_m > 0.1 and not flat.success


def test_a_face_down_garment_is_the_face_up_one_relabelled():
    mesh = build_mesh(default_spec("long_sleeve"))
    rest = mesh.rest_positions.astype(np.float64)
    identity, mirror = particle_symmetries(rest)
    np.testing.assert_array_equal(identity, np.arange(len(rest)))
    np.testing.assert_array_equal(mirror[mirror], identity)  # an involution
    low, high = rest[:, 2].min(), rest[:, 2].max()  # turned over: the back panel on top
    face_down = np.column_stack([2 * rest[:, 0].mean() - rest[:, 0], rest[:, 1], low + high - rest[:, 2]])
    best = symmetric_alignment(face_down, rest, (identity, mirror), mirror=False)
    assert best.symmetry == 1 and best.distance_m < 0.005
    assert symmetric_alignment(face_down, rest, (identity,), mirror=False).distance_m > 0.1
