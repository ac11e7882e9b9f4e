"""The visibility check: a term the image draws is regressed well below its mean, noise is not."""

from __future__ import annotations

import numpy as np
import pytest

from garmentfw.errors import ConfigError
from garmentfw.learning import Transition
from garmentfw.learning.visibility import image_inputs, main, visibility
from garmentfw.types import PrimitiveKind

SIDE = 32


def _transitions(episodes: int = 25, steps: int = 8, seed: int = 0) -> list[Transition]:
    """Square garments of random size and place; ``area`` is their pixel share, ``noise`` is not seen."""
    rng = np.random.default_rng(seed)
    out = []
    for e in range(episodes):
        for s in range(steps):
            half = int(rng.integers(2, 12))
            row, col = (int(v) for v in rng.integers(half, SIDE - half, size=2))
            mask = np.zeros((SIDE, SIDE), bool)
            mask[row - half:row + half, col - half:col + half] = True
            rgb = np.where(mask[..., None], 200, 30).astype(np.uint8).repeat(3, axis=2)
            terms = {"area": float(mask.mean()), "noise": float(rng.normal()), "half": float(half)}
            out.append(Transition(episode_id=f"e{e}", step_index=s, rgb=rgb,
                                  depth=np.full((SIDE, SIDE), 1.0, np.float32), mask=mask,
                                  kind=PrimitiveKind.FLING, transform_index=0, pixel=(0, 0),
                                  reward=0.0, reward_terms=terms))
    return out


def test_a_drawn_term_is_seen_and_noise_is_not():
    result = visibility(_transitions(), terms=("area", "noise"), given=(), size=16,
                        updates=300, batch_size=32, every=100)
    area, noise = result["best_ratio"]
    assert result["held_out"] == 5 * 8 and result["train"] == 20 * 8
    assert area < 0.3
    assert noise > 0.9
    # with no given terms the baseline line is the training mean: a ratio of about 1
    assert all(0.95 < r < 1.3 for r in result["baseline_ratio"])
    assert not result["goal_channel"]


def test_the_baseline_line_explains_a_term_that_is_a_line_of_the_given_one():
    result = visibility(_transitions(), terms=("area", "noise"), given=("half",), size=16,
                        updates=10, batch_size=8, every=10)
    area, noise = result["baseline_ratio"]
    assert area < 0.2          # the area is nearly linear in the half side over this range
    assert noise > 0.95


def test_inputs_pool_the_image_and_centre_the_depth():
    t = _transitions(episodes=1, steps=1)[0]
    images = image_inputs([t], 16)
    assert images.shape == (1, 5, 16, 16)
    assert images[0, 3].mean() == pytest.approx(t.mask.mean())
    assert np.abs(images[0, 4]).max() == 0.0  # flat depth minus its median
    with pytest.raises(ConfigError, match="must divide"):
        image_inputs([t], 12)


def test_an_unknown_term_names_the_known_ones():
    with pytest.raises(ConfigError, match=r"no term 'r_x'.*area"):
        visibility(_transitions(episodes=5, steps=1), terms=("r_x",), updates=1)


def test_no_updates_is_refused_in_one_line():
    with pytest.raises(ConfigError, match="at least 1, got 0"):
        visibility(_transitions(episodes=5, steps=1), terms=("area",), updates=0)


def test_the_command_refuses_a_missing_folder_in_one_line(tmp_path, capsys):
    assert main([str(tmp_path / "nothing")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and "\n" not in err


def test_the_action_channels_mark_the_decoded_points():
    from garmentfw.learning.visibility import action_channels
    from garmentfw.spatial import transform_set
    from garmentfw.spatial.actions import action_offsets_px

    transforms = transform_set(image_size=(SIDE, SIDE))
    t = _transitions(episodes=1, steps=1)[0]
    k, pixel = len(transforms) - 1, (12, 14)
    moved = Transition(episode_id="e", step_index=0, rgb=t.rgb, depth=t.depth, mask=t.mask,
                       kind=PrimitiveKind.FLING, transform_index=k, pixel=pixel, reward=0.0)
    expected = transforms.to_original(k, np.asarray(pixel, float)
                                      + action_offsets_px(transforms, PrimitiveKind.FLING))
    channels = action_channels(moved, transforms, SIDE)
    assert channels.shape == (3, SIDE, SIDE)
    for blob, point in zip(channels[:2], expected, strict=True):
        peak = np.unravel_index(blob.argmax(), blob.shape)
        assert np.abs(np.array(peak) - point).max() <= 0.5 + 1e-9
    assert (channels[2] == 1.0).all()  # a fling
    assert image_inputs([moved], 16, transforms=transforms).shape == (1, 8, 16, 16)
