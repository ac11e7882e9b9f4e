"""Built-in recorders (``recorder=mcap|lerobot|none``) and the ``record`` benchmark."""

from __future__ import annotations

from garmentfw.export.config import LeRobotSinkConfig
from garmentfw.hooks import hookimpl
from garmentfw.record.config import McapSinkConfig
from garmentfw.registry import ComponentFactory


@hookimpl
def garmentfw_register_sinks() -> dict[str, ComponentFactory]:
    """The MCAP recorder (default), the LeRobot recorder and the null recorder."""
    return {
        "mcap": ComponentFactory(
            target="garmentfw.record.sink:McapSink", config=McapSinkConfig,
            summary="one Foxglove-ready, crash-safe MCAP file per episode (default)"),
        "lerobot": ComponentFactory(
            target="garmentfw.export.sink:LeRobotSink", config=LeRobotSinkConfig,
            summary="write a LeRobot v3 dataset during the run (needs garmentfw[lerobot])"),
        "none": ComponentFactory(
            target="garmentfw.record.null:NullSink", summary="record nothing"),
    }


@hookimpl
def garmentfw_register_benchmarks() -> dict[str, ComponentFactory]:
    """``garmentfw bench record``."""
    return {
        "record": ComponentFactory(
            target="garmentfw.bench.record:main",
            summary="MCAP recording overhead per episode; export time vs lerobot's own writer"),
    }
