"""Nested states (an optimizer's ``state_dict``) as named tensors plus a JSON skeleton.

Tensors become ``{"__tensor__": name}`` (the name is their path, e.g. ``state.0.exp_avg``);
tuples ``{"__tuple__": [...]}``; a mapping whose keys are not all plain strings
``{"__dict__": [[key, value], ...]}`` (so integer parameter ids stay integers); numbers,
strings, bools and None stay as they are. :func:`unflatten` inverts :func:`flatten` exactly.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import torch

__all__ = ["flatten", "unflatten"]

_TENSOR, _TUPLE, _DICT = "__tensor__", "__tuple__", "__dict__"
_SCALARS = (bool, int, float, str, type(None))


def flatten(tree: Any, *, prefix: str = "") -> tuple[dict[str, torch.Tensor], Any]:
    """``(tensors by name, JSON-serialisable skeleton)`` of a nested state.

    Raises:
        TypeError: A leaf is neither a tensor nor a JSON scalar.

    """
    import torch

    tensors: dict[str, torch.Tensor] = {}

    def walk(node: Any, path: str) -> Any:
        if isinstance(node, torch.Tensor):
            if path in tensors:
                raise TypeError(f"two tensors of the state are both named {path!r}")
            tensors[path] = node.detach().cpu().contiguous()
            return {_TENSOR: path}
        if isinstance(node, Mapping):
            if all(isinstance(k, str) and not k.startswith("__") for k in node):
                return {k: walk(v, f"{path}.{k}" if path else k) for k, v in node.items()}
            pairs = []
            for k, v in node.items():
                if not isinstance(k, _SCALARS):
                    raise TypeError(f"{path or 'state'}: key {k!r} is not a JSON scalar")
                pairs.append([k, walk(v, f"{path}.{k}" if path else str(k))])
            return {_DICT: pairs}
        if isinstance(node, tuple | list):
            items = [walk(v, f"{path}.{i}" if path else str(i)) for i, v in enumerate(node)]
            return {_TUPLE: items} if isinstance(node, tuple) else items
        if isinstance(node, _SCALARS):
            return node
        raise TypeError(f"{path or 'state'}: cannot store a {type(node).__name__} (tensors and JSON "
                        "scalars only)")

    skeleton = walk(tree, prefix)
    return tensors, skeleton


def unflatten(skeleton: Any, tensors: Mapping[str, torch.Tensor]) -> Any:
    """The nested state :func:`flatten` took apart.

    Raises:
        KeyError: The skeleton names a tensor that ``tensors`` lacks.

    """
    if isinstance(skeleton, list):
        return [unflatten(v, tensors) for v in skeleton]
    if isinstance(skeleton, dict):
        if set(skeleton) == {_TENSOR}:
            return tensors[skeleton[_TENSOR]]
        if set(skeleton) == {_TUPLE}:
            return tuple(unflatten(v, tensors) for v in skeleton[_TUPLE])
        if set(skeleton) == {_DICT}:
            return {k: unflatten(v, tensors) for k, v in skeleton[_DICT]}
        return {k: unflatten(v, tensors) for k, v in skeleton.items()}
    return skeleton
