"""``garmentfw plugins [--json]``: registered components by kind, with their distributions."""

from __future__ import annotations

import argparse
import json

from garmentfw import registry
from garmentfw.hooks.manager import autoload_disabled


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``plugins`` subcommand."""
    parser = subparsers.add_parser(
        "plugins", help="list registered components by kind",
        description="List every registered component by kind with the distribution and version "
        "that provides it.",
    )
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.set_defaults(func=_run)


def listing() -> dict[str, list[dict[str, str]]]:
    """Kind group -> components (name, distribution, version, summary)."""
    return {
        kind.group: [
            {"name": e.name, "distribution": e.distribution, "version": e.version,
             "summary": e.factory.summary}
            for e in registry.components(kind).values()
        ]
        for kind in registry.ComponentKind
    }


def _run(args: argparse.Namespace) -> int:
    table = listing()
    if args.json:
        print(json.dumps(table, indent=2))
        return 0
    if autoload_disabled():
        print("(external plugin autoload is off: GARMENTFW_DISABLE_PLUGIN_AUTOLOAD)")
    for group, entries in table.items():
        print(f"{group}:")
        for e in entries or [{"name": "(none)", "distribution": "", "version": "", "summary": ""}]:
            source = f"{e['distribution']} {e['version']}".strip()
            print(f"  {e['name']:22s} {source:32s} {e['summary']}")
    return 0
