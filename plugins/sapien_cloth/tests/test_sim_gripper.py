"""The pinch gripper and the gripper force sensors."""

from __future__ import annotations

import numpy as np
import pytest
from garmentfw_sapien_cloth.config import SapienClothConfig
from garmentfw_sapien_cloth.gripper import MeshGraph, contact_particle, pinch
from garmentfw_sapien_cloth.simulator import SapienClothSimulator

from garmentfw.garments import BACK, FRONT, SEAM, build_mesh, default_spec
from garmentfw.primitives._motion import cloth_tension_n
from garmentfw.types import TaskSpec

PAD_M = SapienClothConfig().pad_radius_m


def _folded_towel() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A towel folded in half along x = 0 (the +x half laid over the -x half, one layer gap up).

    Returns (folded positions, rest positions, triangles).
    """
    mesh = build_mesh(default_spec("towel"))
    rest = mesh.rest_positions.astype(np.float64)
    folded = rest.copy()
    over = rest[:, 0] > 0
    folded[over, 0] = -rest[over, 0]
    folded[over, 2] += mesh.layer_gap_m
    return folded, rest, mesh.triangles


def test_pinch_on_a_fold_takes_the_top_layer_and_its_neighbours_only():
    folded, rest, triangles = _folded_towel()
    graph = MeshGraph.from_triangles(triangles, len(rest))
    for point in ([-0.1, 0.0], [-0.2, 0.1], [-0.05, -0.15]):
        contact = contact_particle(folded, triangles, np.array(point), search_radius_m=0.025)
        assert contact is not None and rest[contact, 0] > 0  # the top layer is touched first
        held = pinch(folded, graph, contact, pad_radius_m=PAD_M)
        assert 3 <= len(held) <= 9
        assert (rest[held, 0] > 0).all()  # no particle of the layer below
        assert (np.linalg.norm(folded[held] - folded[contact], axis=1) <= PAD_M + 1e-9).all()
        # every held particle is reached from the contact along edges between held particles
        reached, frontier = {contact}, [contact]
        while frontier:
            i = frontier.pop()
            for j in graph.neighbours(i):
                if int(j) in set(held.tolist()) - reached:
                    reached.add(int(j))
                    frontier.append(int(j))
        assert reached == set(held.tolist())
        # the 3-D sphere of the same radius would have pinned both layers together
        sphere = np.flatnonzero(np.linalg.norm(folded - folded[contact], axis=1) <= PAD_M)
        assert (rest[sphere, 0] < 0).any()


def test_a_pinch_through_the_stack_takes_the_layers_below_too():
    folded, rest, triangles = _folded_towel()
    graph = MeshGraph.from_triangles(triangles, len(rest))
    contact = contact_particle(folded, triangles, np.array([-0.1, 0.0]), search_radius_m=0.025)
    top = pinch(folded, graph, contact, pad_radius_m=PAD_M)
    stack = pinch(folded, graph, contact, pad_radius_m=PAD_M, stack_depth_m=0.03)
    assert set(top.tolist()) < set(stack.tolist())
    below = np.setdiff1d(stack, top)
    assert (rest[below, 0] < 0).all()  # the extra ones are the layer below, under the pads
    assert (np.linalg.norm(folded[below, :2] - folded[contact, :2], axis=1) <= PAD_M + 1e-9).all()
    assert (folded[below, 2] <= folded[contact, 2]).all()


def test_pinch_on_a_garment_takes_one_layer_and_both_at_a_seam():
    mesh = build_mesh(default_spec("long_sleeve"))
    pos = mesh.rest_positions.astype(np.float64)
    graph = MeshGraph.from_triangles(mesh.triangles, mesh.particle_count)
    contact = contact_particle(pos, mesh.triangles, np.array([0.0, 0.0]), search_radius_m=0.025)
    held = pinch(pos, graph, contact, pad_radius_m=PAD_M)
    assert (mesh.layer[held] == FRONT).all() and len(held) >= 3  # the front layer lies on top
    seam = int(np.flatnonzero(mesh.layer == SEAM)[len(np.flatnonzero(mesh.layer == SEAM)) // 2])
    at_seam = pinch(pos, graph, seam, pad_radius_m=PAD_M)
    layers = set(mesh.layer[at_seam].tolist())
    assert {SEAM, BACK, FRONT} <= layers or {SEAM, FRONT} <= layers


def test_a_grasp_off_the_cloth_misses():
    folded, _rest, triangles = _folded_towel()
    assert contact_particle(folded, triangles, np.array([0.6, 0.6]), search_radius_m=0.025) is None
    edge = contact_particle(folded, triangles, np.array([0.01, 0.0]), search_radius_m=0.025)
    assert edge is not None  # just beyond the fold line: the edge particle


@pytest.fixture(scope="module")
def sim():
    simulator = SapienClothSimulator()
    yield simulator
    simulator.close()


def _hang_towel(sim: SapienClothSimulator, apart_m: float) -> tuple[float, float]:
    """Grasp the towel's top edge at x = -+0.15 m (0.3 m apart along the edge), lift it to
    0.6 m with the grippers ``apart_m`` apart, let it hang; returns (weight N, half-span)."""
    spec = default_spec("towel")
    rest = build_mesh(spec).rest_positions
    task = TaskSpec(task_id="towel/hang", seed=0, garment=spec, mass_kg=0.8,
                    initial_positions=rest)
    sim.reset(task)
    top = float(rest[:, 1].max())
    sim.grasp({"left": np.array([-0.15, top, 0.0]), "right": np.array([0.15, top, 0.0])})
    for z in (0.1, 0.6):
        sim.move({"left": np.array([-apart_m / 2, 0.0, z]),
                  "right": np.array([apart_m / 2, 0.0, z])}, speed_m_s=0.5)
    sim.settle(max_time_s=1.0)
    return 0.8 * 9.81, 0.15


def test_force_sensors_carry_the_weight_and_read_tension_as_the_grippers_part(sim):
    weight, _ = _hang_towel(sim, 0.16)
    forces = sim.gripper_forces_n(("left", "right"))
    assert -(forces["left"][2] + forces["right"][2]) == pytest.approx(weight, rel=0.1)
    along = np.array([1.0, 0.0, 0.0])
    slack, load = cloth_tension_n(sim, ("left", "right"), along)
    assert abs(slack) < 0.15 * load  # slack cloth between the grippers: hardly any tension
    readings = []
    for apart in np.arange(0.18, 0.345, 0.02):
        sim.move({"left": np.array([-apart / 2, 0.0, 0.6]),
                  "right": np.array([apart / 2, 0.0, 0.6])}, speed_m_s=0.2)
        sim.settle(max_time_s=0.2)
        readings.append(cloth_tension_n(sim, ("left", "right"), along)[0])
    readings = np.array(readings)
    assert readings[-1] > 1.5 * load  # past the 0.3 m along the edge: taut (1.8 x measured)
    assert (np.diff(readings) > -0.1 * load).all()  # rises as they part
    assert readings[:3].max() < 0.5 * load
    assert sim.gripper_forces_n(("left",))["left"].shape == (3,)
    sim.release()
    sim.settle(max_time_s=0.1)
    assert np.allclose(sim.gripper_forces_n(("left", "right"))["left"], 0.0)
