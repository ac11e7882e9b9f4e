"""``garmentfw inspect FILE`` and ``garmentfw inspect --recover IN OUT``."""

from __future__ import annotations

import argparse
import collections
from pathlib import Path

from garmentfw.errors import RecordingError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``inspect`` subcommand."""
    parser = subparsers.add_parser(
        "inspect",
        help="show an episode file's topics, counts, duration and metadata, a run directory's "
        "state, or recover a file",
        description="Print the topics, message counts, duration and metadata of an MCAP episode; "
        "for a run directory, its status (interrupted when its process is gone) and its last "
        "complete episode. With --recover IN OUT, write every complete chunk of a truncated file "
        "to a valid OUT.",
    )
    parser.add_argument("file", nargs="?", type=Path, help="episode .mcap file or run directory")
    parser.add_argument("--recover", nargs=2, type=Path, metavar=("IN", "OUT"),
                        help="write the complete chunks of IN to OUT")
    parser.add_argument("--heads", action="store_true",
                        help="for a training run directory: each head on all of its held-out "
                             "transitions (latest checkpoint), with bootstrap intervals")
    parser.add_argument("--strip", type=Path, metavar="PNG",
                        help="also render a frame strip of FILE (images before each step)")
    parser.add_argument("--strip-steps", type=int, default=6, metavar="N",
                        help="steps in the strip (default 6)")
    parser.add_argument("--strip-last", action="store_true",
                        help="the strip shows the last N steps instead of the first")
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    if args.recover:
        from garmentfw.record import read_episode
        from garmentfw.record.recover import recover  # the module shares the function's name

        source, output = args.recover
        done = recover(source, output)
        steps = len(read_episode(output, allow_incomplete=True).steps)
        problem = f" ({done.problem})" if done.problem else " (the input was complete)"
        print(f"recovered {done.messages} messages, {done.chunks} chunks, {steps} complete steps "
              f"into {output}{problem}")
        return 0
    if args.file is None:
        raise RecordingError("inspect needs FILE, or --recover IN OUT")
    if args.heads:
        from garmentfw.learning.headcheck import head_table, run_head_checks

        path, steps, checks = run_head_checks(args.file)
        print(f"{path} ({steps} env steps): each head on every held-out transition against the "
              "training mean (ratio below 1: better than the mean; 95 % bootstrap intervals)")
        print(head_table(checks))
        return 0
    if args.file.is_dir():
        from garmentfw.rollout.runstate import describe_run

        print(describe_run(args.file))
        return 0
    print(describe(args.file))
    if args.strip:
        from garmentfw.record.strip import render_strip

        print(f"wrote {render_strip(args.file, args.strip, max_steps=args.strip_steps, last=args.strip_last)}")
    return 0


def describe(path: Path) -> str:
    """The report ``garmentfw inspect FILE`` prints."""
    from garmentfw.keys import TOPIC
    from garmentfw.record import scan

    found = scan(path)
    counts = collections.Counter(m.channel_id for m in found.messages)
    times = [m.log_time for m in found.messages]
    duration = (max(times) - min(times)) / 1e9 if times else 0.0
    steps = counts.get(next((c for c, ch in found.channels.items() if ch.topic == TOPIC.METRICS), -1), 0)
    header = found.header
    lines = [
        f"{path}: {len(found.messages)} messages, {found.chunks} chunks, {steps} steps, "
        f"{duration:.3f} s of simulated time"
        + (f" (profile {header.profile!r}, written by {header.library})" if header else ""),
        "checks passed: " + (", ".join(found.checks) or "none"),
        "topics:",
    ]
    for cid, channel in sorted(found.channels.items(), key=lambda c: c[1].topic):
        schema = found.schemas.get(channel.schema_id)
        name = schema.name if schema else "(no schema)"
        lines.append(f"  {channel.topic:26s} {counts.get(cid, 0):6d}  {name} ({channel.message_encoding})")
    lines.append("metadata:")
    for record in found.metadata:
        for key, value in record.metadata.items():
            shown = value if len(value) <= 100 else value[:97] + "..."
            lines.append(f"  {record.name}.{key}: {shown}")
    return "\n".join(lines)
