"""The training budget and hash of the checkpoints a run's config names.

A learned component's config names its checkpoint (``policy.checkpoint: cpu`` or a folder);
a name is looked up among the checkpoints its plugin ships (the component module's
``SHIPPED`` folder, e.g. ``plugins/apsnet/garmentfw_apsnet/checkpoints``). The checkpoint's
``checkpoint.json`` says what it was trained with: a policy's environment steps, updates
(those on offline data among them) and training recipe (``train``), a keypoint detector's
epochs and dataset. The hash is the SHA-256 of its ``weights.safetensors``, next to the one its
``checkpoint.json`` recorded when it was written.
"""

from __future__ import annotations

import hashlib
import importlib
import json
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from garmentfw.errors import GarmentfwError
from garmentfw.registry import ComponentKind, get

__all__ = ["CheckpointInfo", "budget_text", "checkpoints_of", "recipe_text"]

_WEIGHTS = "weights.safetensors"
_NO_TRAINING = {"random": "untrained (random actions)",
                "scripted": "scripted (privileged keypoints), no training"}


@dataclass(frozen=True)
class CheckpointInfo:
    """One checkpoint a run's config names, with what it was trained with."""

    role: str
    """Where the config names it: ``policy``, ``policy.unfold``, ``policy.keypoints``."""
    component: str
    """The component's registered name (``apsnet``, ``deeplab``)."""
    checkpoint: str
    """The config's value (``cpu`` or a folder)."""
    folder: Path | None = None
    """The checkpoint folder, None when it cannot be found."""
    weights_sha256: str = ""
    """SHA-256 of ``weights.safetensors`` as it is now."""
    recorded_sha256: str = ""
    """SHA-256 that ``checkpoint.json`` recorded for it."""
    progress: Mapping[str, Any] = field(default_factory=dict)
    """A policy's ``env_steps``, ``updates``, ``episodes``, ``offline_updates``."""
    train: Mapping[str, Any] = field(default_factory=dict)
    """A policy's training recipe (``train`` of its run config, ``preset``, epsilon half-life)."""
    detector: Mapping[str, Any] = field(default_factory=dict)
    """A keypoint detector's ``epochs``, ``dataset``, ``preset``."""
    problem: str = ""
    """Why the folder or its files could not be read (empty when they could)."""
    shipped: str = ""
    """The shipped checkpoint with the same weights (``pp_cpu``), when the config names a copy."""
    category: str = ""
    """A keypoint detector's garment category (it has one network per category)."""

    @property
    def name(self) -> str:
        """How tables name it: the component and its shipped name (or the config's value)."""
        return f"{self.component} {self.shipped or self.checkpoint}" + (f" ({self.category})" if self.category else "")


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _shipped(kind: ComponentKind, name: str) -> Path | None:
    try:
        target = get(kind, name).factory.target
        module = importlib.import_module(target.partition(":")[0]) if isinstance(target, str) else None
    except (GarmentfwError, ImportError):
        return None
    shipped = getattr(module, "SHIPPED", None)
    return Path(shipped) if shipped is not None else None


def _same_as_shipped(kind: ComponentKind, name: str, sha256: str, category: str) -> str:
    """The name of the shipped checkpoint whose recorded weights hash is ``sha256``, or ``""``."""
    shipped = _shipped(kind, name)
    if shipped is None or not shipped.is_dir():
        return ""
    for folder in sorted(p for p in shipped.iterdir() if p.is_dir()):
        manifest = folder / category / "checkpoint.json" if kind is ComponentKind.KEYPOINT_DETECTOR else (
            folder / "checkpoint.json")
        try:
            files = json.loads(manifest.read_text()).get("files") or {}
        except (OSError, ValueError):
            continue
        if (files.get(_WEIGHTS) or {}).get("sha256") == sha256:
            return folder.name
    return ""


def _folder(kind: ComponentKind, name: str, checkpoint: str, category: str) -> Path | None:
    path = Path(checkpoint).expanduser()
    if not path.is_dir():
        shipped = _shipped(kind, name)
        path = shipped / checkpoint if shipped is not None else path
    if kind is ComponentKind.KEYPOINT_DETECTOR:
        path = path / category  # one network per category
    return path if path.is_dir() else None


def _info(role: str, kind: ComponentKind, node: Mapping[str, Any], task_category: str) -> CheckpointInfo:
    name, checkpoint = str(node.get("name")), str(node.get("checkpoint") or "")
    category = task_category if kind is ComponentKind.KEYPOINT_DETECTOR else ""
    folder = _folder(kind, name, checkpoint, category)
    if folder is None:
        return CheckpointInfo(role, name, checkpoint, problem=f"checkpoint {checkpoint!r} of {name} not found",
                              category=category)
    try:
        manifest = json.loads((folder / "checkpoint.json").read_text())
        weights = _sha256(folder / _WEIGHTS)
    except (OSError, ValueError) as error:
        return CheckpointInfo(role, name, checkpoint, folder, problem=f"{folder}: {error}", category=category)
    config = manifest.get("config") or {}
    recorded = str(((manifest.get("files") or {}).get(_WEIGHTS) or {}).get("sha256", ""))
    run = config.get("run") or {}
    policy = run.get("policy") or {}
    train = {**(run.get("train") or {}), "preset": policy.get("preset"),
             "epsilon_half_life_steps": policy.get("epsilon_half_life_steps"),
             "category": (run.get("task") or {}).get("category"),
             "resumed_from": [str(r.get("from")) for r in config.get("resumes") or []]} if run else {}
    detector = ({k: config.get(k) for k in ("epochs", "dataset", "preset", "batch_size", "learning_rate")}
                if "epochs" in config else {})
    return CheckpointInfo(role, name, checkpoint, folder, weights, recorded,
                          progress=dict(config.get("progress") or {}), train=train, detector=detector,
                          shipped=_same_as_shipped(kind, name, weights, category), category=category)


def _nodes(config: Mapping[str, Any]) -> Iterator[tuple[str, ComponentKind, Mapping[str, Any]]]:
    policy = config.get("policy") or {}
    if policy.get("name") != "unfold_fold":
        yield "policy", ComponentKind.POLICY, policy
        return
    unfold = policy.get("unfold")
    if isinstance(unfold, Mapping) and policy.get("max_unfold_steps") != 0:
        yield "policy.unfold", ComponentKind.POLICY, unfold
    keypoints = policy.get("keypoints")
    if isinstance(keypoints, Mapping) and keypoints.get("name") not in (None, "privileged"):
        yield "policy.keypoints", ComponentKind.KEYPOINT_DETECTOR, keypoints


def checkpoints_of(config: Mapping[str, Any]) -> tuple[CheckpointInfo, ...]:
    """The checkpoints of a run's learned components (policy, unfolding policy, detector)."""
    category = str((config.get("task") or {}).get("category") or "")
    return tuple(_info(role, kind, node, category) for role, kind, node in _nodes(config)
                 if node.get("checkpoint"))


def _one(info: CheckpointInfo, reference_steps: int | None) -> str:
    if info.problem:
        return f"{info.name}: unknown ({info.problem})"
    if info.detector:
        return f"{info.name}: {info.detector.get('epochs')} epochs on {info.detector.get('dataset')}"
    steps = int(info.progress.get("env_steps", 0))
    updates, offline = int(info.progress.get("updates", 0)), int(info.progress.get("offline_updates", 0))
    share = (f" ({100.0 * steps / reference_steps:.1f} % of the paper's {reference_steps:,})"
             if reference_steps else "")
    trained_on = info.train.get("category")
    return (f"{info.name}: {steps:,} env steps{share}, {updates:,} updates"
            + (f" ({offline:,} offline)" if offline else "") + (f", on {trained_on}" if trained_on else ""))


def budget_text(config: Mapping[str, Any], *, infos: tuple[CheckpointInfo, ...] | None = None,
                reference_steps: int | None = None) -> str:
    """One line: what the learned parts of a run's config were trained with.

    Args:
        config: The run's resolved config.
        infos: Its :func:`checkpoints_of`, when already read.
        reference_steps: The published budget (environment steps) each share is of; None: no share.

    """
    policy = config.get("policy") or {}
    infos = checkpoints_of(config) if infos is None else infos
    if infos:
        return "; ".join(f"{i.role}: {_one(i, reference_steps)}" if i.role != "policy" else _one(i, reference_steps)
                         for i in infos)
    if policy.get("name") == "unfold_fold":
        return "no learned part used (ground-truth keypoints, no unfolding)" if policy.get(
            "max_unfold_steps") == 0 else "unfolding policy without a checkpoint"
    if "checkpoint" in policy:
        return "untrained (no checkpoint: initial weights)"
    return _NO_TRAINING.get(str(policy.get("name")), f"{policy.get('name')}: no checkpoint")


def recipe_text(info: CheckpointInfo) -> str:
    """The training recipe of a checkpoint in one line (from its ``checkpoint.json``)."""
    if info.detector:
        d = info.detector
        return (f"{d.get('preset')} preset, {d.get('epochs')} epochs, batch {d.get('batch_size')}, "
                f"learning rate {d.get('learning_rate')}, on {d.get('dataset')}")
    t = info.train
    if not t:
        return "not recorded"
    data = ", ".join(str(d) for d in t.get("data") or [])
    text = (f"{t.get('preset')} preset, {t.get('category') or 'its'} training tasks, {int(t.get('env_steps', 0)):,} env steps at {t.get('updates_per_step')} "
            f"updates per step, batch {t.get('batch_size')}, buffer {int(t.get('buffer_capacity', 0)):,}, "
            f"epsilon half-life {float(t.get('epsilon_half_life_steps') or 0):g} steps")
    if t.get("offline_updates"):
        text += f", first {int(t['offline_updates']):,} updates offline on {data or 'recorded runs'}"
    resumed = [str(r) for r in t.get("resumed_from") or []] or (
        [str(t["resume_from"])] if t.get("resume_from") else [])
    if resumed:
        text += f", resumed from {', '.join(resumed)}"
    return text
