"""Checkpoints: exact resumption of a tiny learner, atomic writes, clear errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("safetensors")

from garmentfw.errors import CheckpointError  # noqa: E402
from garmentfw.learning import (  # noqa: E402
    EpsilonSchedule,
    Learner,
    LearnerState,
    ReplayBuffer,
    load_checkpoint,
    save_checkpoint,
)
from garmentfw.learning._tree import flatten, unflatten  # noqa: E402


class TinyLearner:
    """A two-layer regressor of the reward from four image statistics, trained with Adam."""

    def __init__(self, seed: int) -> None:
        generator = torch.Generator().manual_seed(seed)
        self.model = torch.nn.Sequential(torch.nn.Linear(4, 8), torch.nn.ReLU(), torch.nn.Linear(8, 1))
        with torch.no_grad():
            for p in self.model.parameters():
                p.copy_(0.3 * torch.randn(p.shape, generator=generator))
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=1e-2)

    def update(self, batch):
        x = torch.from_numpy(np.stack([batch["depth"].mean((1, 2)), batch["mask"].mean((1, 2)),
                                       batch["rgb"].mean((1, 2, 3)) / 255, batch["transform_index"]],
                                      1).astype(np.float32))
        y = torch.from_numpy(batch["reward"])[:, None]
        loss = torch.nn.functional.mse_loss(self.model(x), y)
        self.optimizer.zero_grad()
        loss.backward()
        self.optimizer.step()
        return {"mse": float(loss.detach())}

    def state(self):
        return LearnerState(weights=self.model.state_dict(), optimizer=self.optimizer.state_dict())

    def load_state(self, state):
        self.model.load_state_dict(state.weights)
        self.optimizer.load_state_dict(state.optimizer)

    def policy_weights(self):
        return {k: v.detach().clone() for k, v in self.model.state_dict().items()}


@pytest.fixture
def trained(make_transition, tmp_path):
    """A learner after three updates, its generators and buffer, saved at ``tmp_path/ckpt``."""
    buffer = ReplayBuffer(10)
    buffer.extend(make_transition(i) for i in range(12))
    rng, generator, learner = np.random.default_rng(0), torch.Generator().manual_seed(0), TinyLearner(0)
    for _ in range(3):
        learner.update(buffer.sample(4, rng))
        torch.rand(2, generator=generator)
    path = save_checkpoint(tmp_path / "ckpt", learner.state(), step=3, schedule=EpsilonSchedule(floor=0.01),
                           config={"lr": 0.01, "train": {"batch": [4, 4]}}, rng=rng,
                           torch_rng=generator, buffer=buffer)
    return path, learner, rng, generator, buffer


def test_a_loaded_checkpoint_gives_the_same_next_update_and_draws(trained):
    path, learner, rng, generator, buffer = trained
    checkpoint = load_checkpoint(path)
    fresh = TinyLearner(seed=1)
    assert isinstance(fresh, Learner)
    fresh.load_state(checkpoint.learner)
    rng2, generator2 = checkpoint.numpy_rng(), torch.Generator()
    generator2.set_state(checkpoint.torch_rng_state)
    assert checkpoint.buffer is not None
    batch, batch2 = buffer.sample(4, rng), checkpoint.buffer.sample(4, rng2)
    assert all(np.array_equal(batch[k], batch2[k]) for k in batch)
    assert learner.update(batch) == fresh.update(batch2)
    for (name, a), b in zip(learner.model.state_dict().items(), fresh.model.state_dict().values(), strict=True):
        assert torch.equal(a, b), name  # bitwise
    assert torch.equal(torch.rand(5, generator=generator), torch.rand(5, generator=generator2))
    assert np.array_equal(rng.random(3), rng2.random(3))
    assert checkpoint.step == 3 and checkpoint.schedule == EpsilonSchedule(floor=0.01)
    assert checkpoint.config == {"lr": 0.01, "train": {"batch": [4, 4]}}
    assert {"garmentfw", "torch", "python"} <= set(checkpoint.versions)
    assert not list(path.parent.glob(".*"))  # no staging folder left


def test_the_optimizer_state_round_trips_exactly(trained):
    _, learner, *_ = trained
    state = learner.optimizer.state_dict()
    tensors, skeleton = flatten(state)
    assert "state.0.exp_avg" in tensors and "state.0.step" in tensors
    back = unflatten(json.loads(json.dumps(skeleton)), tensors)
    assert back["param_groups"] == state["param_groups"]  # betas stay a tuple, ids stay ints
    assert back["state"].keys() == state["state"].keys()
    for pid, entry in state["state"].items():
        for key, value in entry.items():
            assert torch.equal(back["state"][pid][key], value) and back["state"][pid][key].dtype == value.dtype


@pytest.mark.parametrize("file", ["weights.safetensors", "optimizer.safetensors", "buffer/rgb.npy"])
def test_a_truncated_file_is_a_clear_one_line_error(trained, file):
    path = trained[0]
    target = path / file
    target.write_bytes(target.read_bytes()[: target.stat().st_size // 2])
    with pytest.raises(CheckpointError, match="truncated") as caught:
        load_checkpoint(path)
    assert "\n" not in str(caught.value) and str(path) in str(caught.value)


def test_an_altered_file_of_the_same_size_is_caught(trained):
    path = trained[0]
    target = path / "weights.safetensors"
    data = bytearray(target.read_bytes())
    data[-1] ^= 0xFF
    target.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match="another checksum"):
        load_checkpoint(path)


def test_a_folder_without_its_manifest_is_incomplete(trained):
    path = trained[0]
    (path / "checkpoint.json").unlink()
    with pytest.raises(CheckpointError, match=r"incomplete or not one: checkpoint\.json is missing"):
        load_checkpoint(path)


def test_a_failed_save_leaves_nothing_behind(tmp_path, monkeypatch, make_transition):
    learner, buffer = TinyLearner(0), ReplayBuffer(3)
    buffer.add(make_transition(0))

    def crash(self, path, **kwargs):
        (path.parent / "partial.npy").write_bytes(b"half")
        raise RuntimeError("disk full")

    monkeypatch.setattr(ReplayBuffer, "save", crash)
    with pytest.raises(RuntimeError, match="disk full"):
        save_checkpoint(tmp_path / "ckpt", learner.state(), step=1, buffer=buffer)
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(CheckpointError, match="cannot store"):
        save_checkpoint(tmp_path / "ckpt", learner.state(), step=1, config={"bad": object()})
    assert list(tmp_path.iterdir()) == []


def test_existing_checkpoints_are_kept_unless_overwritten(trained):
    path, learner, *_ = trained
    with pytest.raises(CheckpointError, match="already exists"):
        save_checkpoint(path, learner.state(), step=4)
    save_checkpoint(path, learner.state(), step=4, overwrite=True)
    checkpoint = load_checkpoint(path)
    assert checkpoint.step == 4 and checkpoint.buffer is None and checkpoint.torch_rng_state is None
    with pytest.raises(CheckpointError, match="no NumPy generator"):
        checkpoint.numpy_rng()


def test_tied_weights_are_saved(tmp_path):
    shared = torch.arange(6.0).reshape(2, 3)
    save_checkpoint(tmp_path / "ckpt", LearnerState(weights={"a": shared, "b": shared, "row": shared[1]}),
                    step=0)
    weights = load_checkpoint(tmp_path / "ckpt").learner.weights
    assert torch.equal(weights["a"], shared) and torch.equal(weights["b"], shared)
    assert torch.equal(weights["row"], shared[1])
