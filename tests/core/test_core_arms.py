"""One source for the arm geometry: the simulator's config, reported in Observation.arms.

Changing the arm bases in the simulator's config (the fake's ``arm_base_x_m``; SAPIEN's
``sim.arms.base_x_m``, checked in the plugin's test_sim_render.py) moves the spatial action
masks, the arm choice and the recorded TF together.
"""

import math

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from garmentfw.camera import pixel_to_world
from garmentfw.keys import TOPIC
from garmentfw.primitives._motion import assign_arms
from garmentfw.record import McapSink, McapSinkConfig
from garmentfw.spatial import TransformSet, arms_for, fling_arms, nearest_arm, observation_masks
from garmentfw.testing import FakeSimulator, FakeSimulatorConfig, FakeTaskSampler
from garmentfw.types import ArmBase, EpisodeMeta, PrimitiveAction, PrimitiveKind, StepRecord

TS = TransformSet(rotations_rad=(0.0,), scales=(1.0,), place_distance_px=9.0)
PICK_PX = (64, 63)  # world (-0.0056, -0.0056) m; its place 9 px to the right: x = +0.0956 m


def _observe(base_x_m: float):
    sim = FakeSimulator(FakeSimulatorConfig(arm_base_x_m=base_x_m))
    return sim, sim.reset(FakeTaskSampler()[0])


def _tf_bases(observation, tmp_path) -> dict[str, tuple[float, ...]]:
    """Child frame -> (x, y, z, qz, qw) of the ``*_base`` transforms recorded for one step."""
    task = FakeTaskSampler()[0]
    action = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.zeros((1, 3)),
                             places_world=np.zeros((1, 3)), arms=("left",))
    step = StepRecord(episode_id="arms", index=0, before=observation, action=action,
                      after=observation, metrics={}, reward_terms={}, reward=0.0)
    sink = McapSink(McapSinkConfig())
    sink.open(EpisodeMeta(episode_id="arms", task=task, seed=0), tmp_path)
    sink.write(step)
    path = sink.close()
    bases = {}
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _, _, _, message in reader.iter_decoded_messages(topics=[TOPIC.TF]):
            for t in message.transforms:
                if t.child_frame_id.endswith("_base"):
                    bases[t.child_frame_id] = (t.translation.x, t.translation.y, t.translation.z,
                                               t.rotation.z, t.rotation.w)
    return bases


def _expected_reach(observation, base: ArmBase) -> np.ndarray:
    """Transform 0 (identity): pick and place both within the arm's disc, from world geometry."""
    rows, cols = np.meshgrid(np.arange(128), np.arange(128), indexing="ij")
    pick = pixel_to_world(observation.camera, np.stack([rows, cols], -1).astype(float))
    place = pixel_to_world(observation.camera, np.stack([rows, cols + 9.0], -1))  # may be off
    near = [np.hypot(p[..., 0] - base.position_m[0], p[..., 1] - base.position_m[1]) <= base.reach_m
            for p in (pick, place)]  # the image: the table goes on, and so do the discs
    return near[0] & near[1]


def test_the_fake_reports_its_configured_arms():
    sim, observation = _observe(0.7)
    assert observation.arms == ArmBase.facing_pair(0.7, reach_m=0.85)
    assert tuple(arm.name for arm in observation.arms) == sim.arms
    left, right = observation.arms
    assert left.position_m == (-0.7, 0.0, 0.0) and left.yaw_rad == 0.0
    assert right.position_m == (0.7, 0.0, 0.0) and right.yaw_rad == pytest.approx(math.pi)
    np.testing.assert_allclose(right.world_from_base()[:3, 0], [-1.0, 0.0, 0.0], atol=1e-12)
    assert fling_arms(observation.arms) == ("left", "right")
    assert nearest_arm(np.array([-0.1, 0.3, 0.0]), observation.arms) == "left"


def test_one_base_x_moves_masks_arm_choice_and_tf_together(tmp_path):
    scenes = {base_x: _observe(base_x)[1] for base_x in (0.765, 0.7)}
    pixel = np.array(PICK_PX, float)
    pick_world = pixel_to_world(scenes[0.765].camera, pixel)
    choices, bases = {}, {}
    for base_x, observation in scenes.items():
        left, right = observation.arms
        assert left.position_m[0] == -base_x and right.position_m[0] == base_x
        # masks: each arm's p&p workspace is exactly the pixels whose pick and place lie in its
        # disc around the base the observation reports
        masks = observation_masks(TS, observation)
        for arm in observation.arms:
            expected = _expected_reach(observation, arm)
            np.testing.assert_array_equal(masks.pick_place_arms[arm.name][0], expected)
        # arm choice: the arm that reaches pick and place, the nearer when both do
        choices[base_x] = arms_for(PrimitiveKind.PICK_PLACE, masks, 0, *PICK_PX, pick_world,
                                   observation.arms)
        # recording: the TF of the arm bases
        bases[base_x] = _tf_bases(observation, tmp_path / str(base_x))
    before, after = (observation_masks(TS, scenes[b]).pick_place_arms["left"][0] for b in scenes)
    assert after.sum() > before.sum() and (after >= before).all()  # the left arm came 6.5 cm in
    # place x = 0.0956 m: 0.861 m from the left base at -0.765 (out of reach), 0.796 m from -0.7
    assert choices[0.765] == ("right",) and choices[0.7] == ("left",)
    for base_x, frames in bases.items():
        assert frames["left_base"][:3] == (-base_x, 0.0, 0.0)
        assert frames["right_base"][:3] == (base_x, 0.0, 0.0)
        assert abs(frames["right_base"][3]) == pytest.approx(1.0)  # turned by pi about z
        assert frames["left_base"][4] == pytest.approx(1.0)


class _LopsidedFake(FakeSimulator):
    """The left base next to the table centre, at x = +0.05 m."""

    def arm_bases(self):
        return (ArmBase("left", (0.05, 0.0, 0.0), 0.0, 0.85), super().arm_bases()[1])


def test_primitives_choose_arms_from_the_observed_bases():
    sim = _LopsidedFake()
    sim.reset(FakeTaskSampler()[0])  # a grasp at x = +0.1 m is nearest to the left base now
    one = PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=np.array([[0.1, 0.0, 0.0]]),
                          places_world=np.zeros((1, 3)))
    assert assign_arms(sim, one) == ("left",)
    two = PrimitiveAction(kind=PrimitiveKind.FLING,
                          picks_world=np.array([[0.3, 0.0, 0.0], [0.2, 0.0, 0.0]]))
    assert assign_arms(sim, two) == ("right", "left")  # the smaller x to the smaller base x
