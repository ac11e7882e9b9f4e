"""ONNX Runtime at decision time: the same maps as eager torch within the tolerance, new weights
taken up, the same actions, and the runtime named in the config."""

from __future__ import annotations

import re

import pytest
import torch

from garmentfw.errors import ConfigError
from garmentfw.spatial import transform_set
from garmentfw.spatial.demo import garment_observation
from garmentfw.types import PrimitiveKind
from garmentfw.valuemaps import (
    FactorizedUNet,
    UNetPreset,
    ValueMapConfig,
    ValueMapInputs,
    ValueMapPolicy,
    seeded,
)
from garmentfw.valuemaps.config import Runtime
from garmentfw.valuemaps.runtime import ONNX_TOLERANCE, OnnxNetwork

PRESET = UNetPreset(widths=(6, 12, 16), stem_stride=4)
BOTH = (PrimitiveKind.FLING, PrimitiveKind.PICK_PLACE)


def _policy(runtime: str, seed: int = 0) -> ValueMapPolicy:
    inputs = ValueMapInputs(transform_set("standard"))
    network = seeded(lambda: FactorizedUNet(inputs.channels, PRESET, encoders=3), seed)
    return ValueMapPolicy(ValueMapConfig(runtime=runtime, device="cpu", threads=1), network, inputs,
                          [0.2, 0.4, 0.4], BOTH, name="three")


@pytest.fixture(scope="module")
def shirts():
    return [garment_observation("long_sleeve", rotation_rad=r, shift_m=(0.04 * r, -0.02))
            for r in (0.0, 0.5, 1.3)]


def test_onnx_maps_match_eager_torch_and_take_new_weights():
    network = seeded(lambda: FactorizedUNet(4, PRESET, encoders=3), 1).eval()
    images = torch.rand(5, 4, 128, 128)
    runtime = OnnxNetwork(network, images, threads=1)
    with torch.no_grad():
        eager = network(images)
        assert float((runtime(images) - eager).abs().max()) <= ONNX_TOLERANCE
        assert float(eager.abs().max()) > 10 * ONNX_TOLERANCE  # the maps are not all zero
        other = torch.rand(9, 4, 128, 128)  # another batch size: the export's axis is dynamic
        assert float((runtime(other) - network(other)).abs().max()) <= ONNX_TOLERANCE
        network.load_state_dict(seeded(lambda: FactorizedUNet(4, PRESET, encoders=3), 2).state_dict())
        stale = runtime(images)
        runtime.reload()
        fresh = runtime(images)
        changed = network(images)
    assert float((fresh - changed).abs().max()) <= ONNX_TOLERANCE
    assert float((stale - changed).abs().max()) > 100 * ONNX_TOLERANCE  # reload() is what took them


def test_both_runtimes_choose_the_same_actions(shirts):
    eager, onnx = _policy("torch"), _policy("onnxruntime")
    for shirt in shirts:
        a, b = eager.value_maps(shirt), onnx.value_maps(shirt)
        assert float((a - b).abs().max()) <= ONNX_TOLERANCE
        first, second = eager.act(shirt), onnx.act(shirt)
        assert first.kind == second.kind
        assert first.info["transformed_pixel"] == second.info["transformed_pixel"]


def test_load_weights_reaches_the_onnx_session(shirts):
    onnx, other = _policy("onnxruntime"), _policy("torch", seed=5)
    before = onnx.value_maps(shirts[0])
    onnx.load_weights(other.network.state_dict())
    after = onnx.value_maps(shirts[0])
    assert float((after - other.value_maps(shirts[0])).abs().max()) <= ONNX_TOLERANCE
    assert float((after - before).abs().max()) > 100 * ONNX_TOLERANCE


def test_the_runtime_is_a_closed_set():
    assert ValueMapConfig(runtime="torch").runtime is Runtime.TORCH
    assert ValueMapConfig().runtime is Runtime.ONNXRUNTIME
    with pytest.raises(ConfigError, match=re.escape("policy.runtime = 'tensorrt'; use torch or onnxruntime")):
        ValueMapConfig(runtime="tensorrt")


def test_one_export_serves_every_network_of_an_architecture():
    from garmentfw.valuemaps import runtime

    images = torch.rand(2, 4, 128, 128)
    first = seeded(lambda: FactorizedUNet(4, PRESET, encoders=3), 7).eval()
    OnnxNetwork(first, images)
    count = len(runtime._EXPORTS)
    second = seeded(lambda: FactorizedUNet(4, PRESET, encoders=3), 8).eval()
    onnx = OnnxNetwork(second, torch.rand(6, 4, 128, 128))
    assert len(runtime._EXPORTS) == count  # the same graph, other weights
    strided = UNetPreset(widths=(6, 12, 16), stem_stride=2)  # the same weight shapes
    OnnxNetwork(seeded(lambda: FactorizedUNet(4, strided, encoders=3), 7).eval(), images)
    assert len(runtime._EXPORTS) == count + 1
    with torch.no_grad():
        assert float((onnx(images) - second(images)).abs().max()) <= ONNX_TOLERANCE
