"""The observation camera's lean shader pack, derived at run time from SAPIEN's own.

SAPIEN's ``default`` pack renders deferred (seven G-buffer targets, a lighting pass and a
composite pass); its ``minimal`` pack shades forward into one colour target and packs camera-space
position (as integer millimetres) with the segmentation id into one integer target. The pack
made here is ``minimal`` with two changes to its fragment shader: position as float metres
(``Position``, as in ``default``) and the segmentation ids as their own target
(``Segmentation``). With this scene's lights (no shadows) it draws the same mask and depth as
``default`` and the same colours except along some cloth edges (0.2 % of the pixels of a
crumpled long sleeve), in about 20 % less time on lavapipe.

The pack is written once per SAPIEN version into the user's cache directory (nothing of SAPIEN's
is shipped with this plugin); when the installed SAPIEN's shaders do not look as expected, the
``default`` pack is used instead.
"""

from __future__ import annotations

import functools
import importlib.metadata
import os
import shutil
import tempfile
import warnings
from pathlib import Path

import sapien

__all__ = ["lean_shader_dir"]

_PACK = "garmentfw_lean"
_EDITS = (  # (SAPIEN's line, ours) in minimal/gbuffer.frag
    ("layout(location = 1) out ivec4 outPositionSegmentation;",
     "layout(location = 1) out vec4 outPosition;\nlayout(location = 2) out uvec4 outSegmentation;"),
    ("outPositionSegmentation = ivec4(ivec3(inPosition * 1000), inSegmentation[1]);",
     "outPosition = inPosition;\n  outSegmentation = inSegmentation;"),
)


def _cache_root() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "garmentfw" / f"sapien-{importlib.metadata.version('sapien')}-shaders"


def _place(staged: Path, final: Path) -> None:
    """Move a finished folder into place, unless another process already did."""
    try:
        os.replace(staged, final)
    except OSError:
        if not final.is_dir():
            raise


@functools.cache
def lean_shader_dir() -> str:
    """Path of the lean pack (built on first use), or ``"default"`` when it cannot be built."""
    root = _cache_root()
    target = root / _PACK
    if (target / "gbuffer.frag").is_file():
        return str(target)
    source = Path(sapien.__file__).parent / "vulkan_shader"
    try:
        text = (source / "minimal" / "gbuffer.frag").read_text()
        if not all(old in text for old, _new in _EDITS):
            raise ValueError(f"unexpected shaders in {source / 'minimal'}")
        for old, new in _EDITS:
            text = text.replace(old, new)
        root.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=root) as folder:  # complete it, then move it in
            staging = Path(folder)
            shutil.copytree(source / "common", staging / "common")  # the pack includes ../common
            shutil.copytree(source / "minimal", staging / _PACK)
            (staging / _PACK / "gbuffer.frag").write_text(text)
            for name in ("common", _PACK):
                _place(staging / name, root / name)
    except (OSError, ValueError) as error:
        if (target / "gbuffer.frag").is_file():  # another process finished it first
            return str(target)
        warnings.warn(f"observation camera uses SAPIEN's default shaders ({error})", stacklevel=2)
        return "default"
    return str(target)
