import numpy as np

from garmentfw.camera import pixel_to_world
from garmentfw.core import seeded_rng
from garmentfw.primitives import PickPlace
from garmentfw.rollout import run_episode
from garmentfw.testing import FakeSimulator, FakeTaskSampler
from garmentfw.types import EpisodeMeta, PrimitiveAction, PrimitiveKind


class _RandomPick:
    """Pick a random garment pixel and pull it 0.1 m towards +x."""

    def reset(self, *, seed):
        self.rng = np.random.default_rng(seed)

    def act(self, observation):
        rows, cols = np.nonzero(observation.mask)
        i = self.rng.integers(rows.size)
        pick = pixel_to_world(observation.camera, np.array([[rows[i], cols[i]]], float))
        return PrimitiveAction(kind=PrimitiveKind.PICK_PLACE, picks_world=pick,
                               places_world=pick + [0.1, 0.0, 0.0])


def _coverage(task, observation):
    return {"mask_pixels": float(observation.mask.sum())}


class _ListSink:
    def __init__(self):
        self.steps, self.frames, self.opened, self.closed = [], [], 0, 0

    def open(self, meta, directory):
        self.opened += 1

    def frame(self, frame):
        self.frames.append(frame)

    def write(self, step):
        self.steps.append(step)

    def close(self):
        self.closed += 1


def _episode(seed, sink=None, dense=False):
    task = FakeTaskSampler().sample(seeded_rng(seed))
    meta = EpisodeMeta(episode_id="e", task=task, seed=seed)
    primitives = {PrimitiveKind.PICK_PLACE: PickPlace()}
    return run_episode(sim=FakeSimulator(), policy=_RandomPick(), primitives=primitives, meta=meta,
                       metrics=[_coverage], sink=sink, max_steps=3, dense=dense)


def test_episode_records_every_step_and_frames():
    sink = _ListSink()
    result = _episode(1, sink, dense=True)
    assert (sink.opened, sink.closed) == (1, 1)
    assert [s.index for s in sink.steps] == [0, 1, 2]
    assert [s.done for s in sink.steps] == [False, False, True]
    assert len(sink.frames) > 3 and all(s.frames for s in sink.steps)
    assert sink.steps[1].before is sink.steps[0].after
    assert result.step_metrics[-1] == sink.steps[-1].metrics
    assert result.primitives == ("pick_place",) * 3


def test_same_seed_same_episode_different_seed_differs():
    a, b, c = _episode(3), _episode(3), _episode(4)
    assert a.step_metrics == b.step_metrics
    assert a.step_metrics != c.step_metrics
