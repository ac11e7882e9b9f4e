"""``garmentfw bench NAME [ARGS...]``: run a registered benchmark."""

from __future__ import annotations

import argparse

from garmentfw import registry
from garmentfw.registry import ComponentKind


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``bench`` subcommand."""
    parser = subparsers.add_parser(
        "bench",
        help="run a benchmark (ratios against a peer measured in the same run)",
        description="Run a registered benchmark; `garmentfw bench --list` shows them. "
        "Arguments after NAME go to the benchmark (e.g. --json).",
    )
    parser.add_argument("name", nargs="?", help="benchmark name")
    parser.add_argument("rest", nargs=argparse.REMAINDER, help="arguments for the benchmark")
    parser.add_argument("--list", action="store_true", help="list the registered benchmarks")
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    table = registry.components(ComponentKind.BENCHMARK)
    if args.list or not args.name:
        for name, entry in table.items():
            print(f"{name:16s} {entry.factory.summary}  [{entry.distribution}]")
        return 0 if args.list or table else 1
    benchmark = registry.get(ComponentKind.BENCHMARK, args.name).factory.load()
    return int(benchmark(list(args.rest)) or 0)
