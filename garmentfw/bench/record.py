"""``garmentfw bench record``: what recording costs, measured against peers in the same run.

- ``record_overhead``: seconds spent inside the MCAP recorder (open, dense frames, steps, close)
  divided by the rest of the episode's wall time (policy, primitives, simulation, metrics), over
  episodes of the real loop (``run_episode``) with registered components. Goal <= 0.05.
- ``export_vs_lerobot``: wall time of ``export_lerobot`` (read the MCAP files, convert, write)
  divided by lerobot's own ``LeRobotDataset.create / add_frame / save_episode / finalize`` on the
  same frames already in memory. Goal <= 1.2. The best of ``--repeats`` runs of each is used.
"""

from __future__ import annotations

import argparse
import gc
import json
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from garmentfw import registry
from garmentfw.registry import ComponentKind
from garmentfw.types import EpisodeMeta, Frame, PrimitiveKind, StepRecord

__all__ = ["main"]

GOALS = {"record_overhead": 0.05, "export_vs_lerobot": 1.2}


class _TimedSink:
    """Forwards to a sink and adds up the wall time spent in it."""

    def __init__(self, sink: Any) -> None:
        self.sink, self.seconds = sink, 0.0

    def _timed(self, method: str, *args: Any) -> Any:
        started = time.perf_counter()
        try:
            return getattr(self.sink, method)(*args)
        finally:
            self.seconds += time.perf_counter() - started

    def open(self, meta: EpisodeMeta, directory: Path) -> None:
        self._timed("open", meta, directory)

    def frame(self, frame: Frame) -> None:
        self._timed("frame", frame)

    def write(self, step: StepRecord) -> None:
        self._timed("write", step)

    def close(self) -> Path | None:
        return self._timed("close")


def _record(args: argparse.Namespace, directory: Path) -> tuple[float, float, list[Path]]:
    """Episodes through the real loop (``run_episode``) with registered components."""
    from garmentfw.record import McapSink
    from garmentfw.rollout import run_episode

    build = registry.build
    sim = build(ComponentKind.SIMULATOR, args.sim)
    sampler = build(ComponentKind.TASK_SAMPLER, args.task)
    primitives = {kind: _primitive(str(kind)) for kind in (PrimitiveKind.FLING,
                                                           PrimitiveKind.PICK_PLACE)}
    policy = build(ComponentKind.POLICY, args.policy)
    metrics = [build(ComponentKind.METRIC, "unfold")]
    reward = build(ComponentKind.REWARD, "cik")
    rng = np.random.default_rng(args.seed)
    total = in_sink = 0.0
    files = []
    try:
        for k in range(args.episodes):
            sink = _TimedSink(McapSink())
            meta = EpisodeMeta(episode_id=f"bench-{k:04d}", task=sampler.sample(rng),
                               seed=args.seed + k)
            result = run_episode(sim=sim, policy=policy, primitives=primitives, meta=meta,
                                 metrics=metrics, reward=reward, sink=sink, episode_dir=directory,
                                 max_steps=args.steps, dense=not args.no_dense)
            total += result.wall_time_s
            in_sink += sink.seconds
            files.append(directory / f"{meta.episode_id}.mcap")
    finally:
        sim.close()
    return total - in_sink, in_sink, files


def _primitive(name: str) -> Any:
    """A registered primitive that flags unreachable actions instead of raising (random policy)."""
    factory = registry.get(ComponentKind.PRIMITIVE, name).factory
    config = factory.config() if factory.config is not None else None
    if config is not None and hasattr(config, "on_unreachable"):
        config.on_unreachable = type(config.on_unreachable)("flag")
    return factory.build(config)


def _peer(files: list[Path], root: Path) -> tuple[float, int]:
    """Time lerobot's own writer on the same frames, prepared in memory beforehand.

    Returns the seconds and the number of frames the dataset holds.
    """
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    from garmentfw.export import episode_frames, layout_of
    from garmentfw.export.lerobot import ROBOT_TYPE
    from garmentfw.record import read_episode

    episodes = [read_episode(path, frames=False) for path in files]
    layout = layout_of(episodes[0].steps[0])
    frames = [list(episode_frames(e.meta, e.steps, layout)) for e in episodes]
    del episodes
    gc.collect()
    started = time.perf_counter()
    dataset = LeRobotDataset.create(repo_id="bench/peer", fps=1, features=layout.features(),
                                    root=root, robot_type=ROBOT_TYPE, use_videos=False,
                                    video_backend="pyav")
    for episode in frames:
        for frame in episode:
            dataset.add_frame(frame)
        dataset.save_episode()
    dataset.finalize()
    return time.perf_counter() - started, int(dataset.meta.total_frames)


def _ours(files: list[Path], out_root: Path) -> tuple[float, int]:
    """Time ``export_lerobot`` of the recorded files; returns the seconds and the frames written."""
    import json as _json

    from garmentfw.export import export_lerobot

    gc.collect()
    started = time.perf_counter()
    root = export_lerobot(files, out_root, "bench/ours")
    seconds = time.perf_counter() - started
    info = _json.loads((root.root / "meta" / "info.json").read_text())
    return seconds, int(info["total_frames"])


def main(argv: list[str]) -> int:
    """Run the benchmark; prints a table, or JSON with ``--json``. Exit 0 (goals are reported)."""
    parser = argparse.ArgumentParser(prog="garmentfw bench record", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--sim", default="fake", help="registered simulator (default fake)")
    parser.add_argument("--task", default="fake", help="registered task sampler (default fake)")
    parser.add_argument("--policy", default="random", help="registered policy (default random)")
    parser.add_argument("--episodes", type=int, default=3, help="episodes (default 3)")
    parser.add_argument("--steps", type=int, default=5, help="primitives per episode (default 5)")
    parser.add_argument("--no-dense", action="store_true", help="record no dense frames")
    parser.add_argument("--repeats", type=int, default=5, help="export timing repeats (default 5)")
    parser.add_argument("--seed", type=int, default=0, help="task and episode seed")
    args = parser.parse_args(argv)
    try:
        import datasets

        datasets.disable_progress_bars()  # type: ignore[attr-defined]
    except ImportError:
        pass
    with tempfile.TemporaryDirectory(prefix="garmentfw-bench-") as tmp:
        work = Path(tmp)
        episode_s, record_s, files = _record(args, work / "episodes")
        import lerobot.datasets.lerobot_dataset  # noqa: F401 - import time is nobody's cost

        ours, peer = [], []
        for r in range(args.repeats):  # alternate who goes first
            if r % 2:
                ours.append(_ours(files, work / f"ours-{r}"))
            peer.append(_peer(files, work / f"peer-{r}"))
            if not r % 2:
                ours.append(_ours(files, work / f"ours-{r}"))
    counts = {n for _, n in ours} | {n for _, n in peer}
    if len(counts) != 1:
        raise RuntimeError(f"the export and lerobot's writer stored different frame counts {counts}")
    frames = counts.pop()
    export_s, lerobot_s = min(s for s, _ in ours), min(s for s, _ in peer)
    result = {
        "record_overhead": record_s / episode_s,
        "export_vs_lerobot": export_s / lerobot_s,
        "record_s": record_s, "episode_s": episode_s, "export_s": export_s,
        "lerobot_s": lerobot_s, "episodes": args.episodes, "steps": args.steps,
        "frames": frames, "sim": args.sim, "dense": not args.no_dense, "goals": GOALS,
    }
    if args.json:
        print(json.dumps(result))
        return 0
    print(f"recording: {record_s * 1e3:.1f} ms in the recorder over {episode_s * 1e3:.1f} ms of "
          f"episode ({args.episodes} x {args.steps} steps, sim={args.sim}): "
          f"record_overhead {result['record_overhead']:.3f} (goal <= {GOALS['record_overhead']})")
    print(f"export: {export_s:.3f} s vs lerobot's own writer {lerobot_s:.3f} s on {frames} frames: "
          f"export_vs_lerobot {result['export_vs_lerobot']:.3f} "
          f"(goal <= {GOALS['export_vs_lerobot']})")
    return 0
