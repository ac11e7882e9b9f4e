"""The replay buffer: a real capacity, seeded sampling, exact save/load."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.errors import CheckpointError
from garmentfw.learning import ReplayBuffer, Transition, TransitionSchema


def _filled(make, capacity, count, **kwargs):
    buffer = ReplayBuffer(capacity, **kwargs)
    buffer.extend(make(i) for i in range(count))
    return buffer


def _equal(a, b):
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


@pytest.mark.parametrize("memmap", [False, True])
def test_capacity_is_the_real_size(make_transition, tmp_path, memmap):
    buffer = ReplayBuffer(4, directory=tmp_path / "storage" if memmap else None)
    assert len(buffer) == 0 and buffer.memory_bytes() == 0
    buffer.add(make_transition(0))
    allocated = buffer.memory_bytes()
    assert allocated == 4 * TransitionSchema.of(make_transition(0)).row_bytes()
    buffer.extend(make_transition(i) for i in range(1, 8))  # twice the capacity
    assert len(buffer) == 4 and buffer.added == 8 and buffer.position == 0
    assert buffer.memory_bytes() == allocated  # nothing grows
    held = buffer.contents()
    assert held["step_index"].tolist() == [4, 5, 6, 7]  # the oldest four are gone
    assert np.array_equal(held["rgb"][0], make_transition(4).rgb)
    buffer.add(make_transition(8))
    assert buffer.contents()["step_index"].tolist() == [5, 6, 7, 8]
    if memmap:
        assert (tmp_path / "storage" / "rgb.npy").stat().st_size >= 4 * 8 * 8 * 3


def test_same_seed_same_batch(make_transition):
    buffer = _filled(make_transition, 16, 20)
    first = buffer.sample(32, np.random.default_rng(7))
    again = buffer.sample(32, np.random.default_rng(7))
    other = buffer.sample(32, np.random.default_rng(8))
    assert _equal(first, again)
    assert not np.array_equal(first["step_index"], other["step_index"])
    assert set(first["step_index"].tolist()) <= set(range(4, 20))  # only what is held
    assert first["rgb"].shape == (32, 8, 8, 3)


def test_sampling_an_empty_buffer_says_so():
    with pytest.raises(ValueError, match="empty replay buffer"):
        ReplayBuffer(3).sample(1, np.random.default_rng(0))


def test_other_image_sizes_do_not_fit(make_transition):
    buffer = _filled(make_transition, 4, 1)
    with pytest.raises(ValueError, match=r"images are \(16, 16\)"):
        buffer.add(make_transition(1, size=16))


@pytest.mark.parametrize("count", [0, 3, 11])  # empty, part full, wrapped around
def test_save_load_round_trip_is_exact(make_transition, tmp_path, count):
    buffer = _filled(make_transition, 5, count)
    buffer.save(tmp_path / "saved")
    loaded = ReplayBuffer.load(tmp_path / "saved", directory=tmp_path / "mapped")
    assert (len(loaded), loaded.position, loaded.added, loaded.capacity) == (
        len(buffer), buffer.position, buffer.added, 5)
    assert loaded.schema == buffer.schema and _equal(loaded.contents(), buffer.contents())
    if count:
        assert _equal(loaded.sample(9, np.random.default_rng(1)), buffer.sample(9, np.random.default_rng(1)))
    for b in (buffer, loaded):  # the write position carries on where it was
        b.add(make_transition(99))
    assert _equal(loaded.contents(), buffer.contents())
    assert not list(tmp_path.glob(".*"))  # no staging folder left behind


def test_a_truncated_column_is_a_clear_error(make_transition, tmp_path):
    _filled(make_transition, 5, 3).save(tmp_path / "saved")
    depth = tmp_path / "saved" / "depth.npy"
    depth.write_bytes(depth.read_bytes()[:-10])
    with pytest.raises(CheckpointError, match=r"truncated: depth\.npy has") as caught:
        ReplayBuffer.load(tmp_path / "saved")
    assert "\n" not in str(caught.value)


def test_a_missing_manifest_is_a_clear_error(make_transition, tmp_path):
    _filled(make_transition, 5, 3).save(tmp_path / "saved")
    (tmp_path / "saved" / "buffer.json").write_text('{"format": "garmentfw-replay-buffer", "form')
    with pytest.raises(CheckpointError, match="corrupt or truncated"):
        ReplayBuffer.load(tmp_path / "saved")
    (tmp_path / "saved" / "buffer.json").unlink()
    with pytest.raises(CheckpointError, match=r"buffer\.json is missing"):
        ReplayBuffer.load(tmp_path / "saved")


def test_save_refuses_an_existing_folder(make_transition, tmp_path):
    buffer = _filled(make_transition, 5, 2)
    buffer.save(tmp_path / "saved")
    with pytest.raises(CheckpointError, match="already exists"):
        buffer.save(tmp_path / "saved")
    buffer.add(make_transition(2))
    buffer.save(tmp_path / "saved", overwrite=True)
    assert len(ReplayBuffer.load(tmp_path / "saved")) == 3


def test_capacity_must_be_positive():
    with pytest.raises(ValueError, match="capacity"):
        ReplayBuffer(0)


def test_a_buffer_of_real_transitions(steps):
    buffer = ReplayBuffer(2)
    buffer.extend(Transition.from_step(s) for s in steps)
    assert buffer.contents()["step_index"].tolist() == [1, 2]
    assert buffer.schema is not None and "delta_r_cik" in buffer.schema.term_names
    t = Transition.from_step(steps[2])
    assert buffer.contents()["term.delta_r_cik"][-1] == np.float32(t.reward_terms["delta_r_cik"])
    assert buffer.contents()["term.delta_r_cik"][-1] != 0.0  # the last step changed the cloth
