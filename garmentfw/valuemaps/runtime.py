"""Inference runtimes of a value-map network: eager torch, or ONNX Runtime on the CPU.

A decision runs the network once on the observation under every transform (K images, the
same network the learner trains). :class:`OnnxNetwork` exports the torch module to ONNX once
(the batch axis dynamic, no constant folding, so that every graph initializer is a named
weight of the module) and runs it with ONNX Runtime; new weights are written into the graph's
initializers and a new session is made, without exporting again (about 20 ms for the cpu
presets).

Whether it is faster depends on the network: ``garmentfw bench runtime`` measures each policy
against eager torch on the stored test tasks, with the largest difference of their maps
(within :data:`ONNX_TOLERANCE`) and whether they choose the same actions.
"""

from __future__ import annotations

import copy
import io
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from torch import nn

from garmentfw.valuemaps.config import Runtime

__all__ = ["ONNX_TOLERANCE", "OnnxNetwork", "inference"]

ONNX_TOLERANCE = 1e-4
"""Largest absolute difference, in value-map units (a predicted reward change, in [-1, 1]),
allowed between ONNX Runtime's and eager torch's maps of the same input."""


class OnnxNetwork:
    """A torch value-map network evaluated by ONNX Runtime (inference only, on the CPU).

    Args:
        network: The module; its weights at each :meth:`__call__` are those used (it is
            re-read after :meth:`reload`).
        example: (K, C, H, W) float32 input of the shape decisions use (any K).
        threads: Intra-op threads (>= 1).

    """

    def __init__(self, network: nn.Module, example: torch.Tensor, *, threads: int = 1) -> None:
        import onnxruntime as ort

        self._ort = ort
        self._network = network
        self._threads = max(1, int(threads))
        model = _exported(network, example)
        import onnx

        self._graph = onnx.load_from_string(model)
        unknown = sorted({t.name for t in self._graph.graph.initializer} - set(network.state_dict()))
        if unknown:  # every initializer must be a weight that new weights replace
            raise RuntimeError(f"the ONNX export has initializers that are no weights: {unknown}")
        self._session: Any = None

    def reload(self) -> None:
        """Take the module's current weights at the next call (after ``load_state_dict``)."""
        self._session = None

    def _open(self) -> Any:
        """A session on the module's current weights, written into the exported graph."""
        from onnx import numpy_helper

        ort = self._ort
        options = ort.SessionOptions()
        options.intra_op_num_threads = self._threads
        options.inter_op_num_threads = 1
        options.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        weights = self._network.state_dict()
        for tensor in self._graph.graph.initializer:
            value = np.ascontiguousarray(weights[tensor.name].detach().cpu().numpy(), np.float32)
            tensor.CopyFrom(numpy_helper.from_array(value, tensor.name))
        return ort.InferenceSession(self._graph.SerializeToString(), options,
                                    providers=["CPUExecutionProvider"])

    def __call__(self, images: torch.Tensor) -> torch.Tensor:
        """(K, C, H, W) -> (K, E, P, H, W) value maps, as the module's forward."""
        if self._session is None:
            self._session = self._open()
        array = np.ascontiguousarray(images.detach().cpu().numpy(), np.float32)
        (maps,) = self._session.run(["maps"], {"images": array})
        return torch.from_numpy(maps)


def inference(runtime: Runtime, network: nn.Module, example: torch.Tensor, device: torch.device,
              threads: int) -> Callable[[torch.Tensor], torch.Tensor]:
    """The callable a decision runs the network with (``runtime`` on ``device``)."""
    if runtime is Runtime.ONNXRUNTIME and device.type == "cpu":
        return OnnxNetwork(network, example, threads=threads)
    return network


_EXPORTS: dict[tuple[str, ...], bytes] = {}


def _exported(network: nn.Module, example: torch.Tensor) -> bytes:
    """The ONNX graph of ``network`` for inputs shaped like ``example`` (any batch size).

    Traced from a copy with random weights: equal tensors (the ones and zeros of fresh group
    norms) would be merged into one initializer, and new weights could not differ. The graph
    does not depend on the weights, so one is kept per architecture (the module's repr, its
    weight shapes and the input's shape) for the other policies of this process.
    """
    shapes = ";".join(f"{k}{tuple(v.shape)}" for k, v in network.state_dict().items())
    key = (type(network).__qualname__, repr(network), shapes, str(tuple(example.shape[1:])))
    if key in _EXPORTS:
        return _EXPORTS[key]
    traced = copy.deepcopy(network).cpu()
    generator = torch.Generator().manual_seed(0)
    with torch.no_grad():
        for value in traced.state_dict().values():
            value.copy_(torch.rand(value.shape, generator=generator))
    buffer = io.BytesIO()
    with torch.no_grad(), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # tracer notes on shape checks that hold for any K
        torch.onnx.export(traced, (example.contiguous().cpu(),), buffer,  # type: ignore[arg-type]
                          input_names=["images"], output_names=["maps"],
                          dynamic_axes={"images": {0: "k"}, "maps": {0: "k"}},
                          do_constant_folding=False, dynamo=False, opset_version=17)
    _EXPORTS[key] = buffer.getvalue()
    return _EXPORTS[key]
