"""``garmentfw``: the command-line entry point.

Each module of :mod:`garmentfw.cli` other than this one is a subcommand: it exposes
``register(subparsers)``, which adds its parser and sets ``func`` (``args -> exit code``).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence

import garmentfw
import garmentfw.cli as cli_package
from garmentfw.errors import GarmentfwError, Interrupted
from garmentfw.rollout.signals import EXIT_CODES, terminate_as_interrupt

_NOT_SUBCOMMANDS = {"main", "common"}


def build_parser() -> argparse.ArgumentParser:
    """The parser with every subcommand module registered."""
    parser = argparse.ArgumentParser(
        prog="garmentfw",
        description="Robotic garment manipulation: run recipes, list plugins, record and export.",
    )
    parser.add_argument("--version", action="version", version=f"garmentfw {garmentfw.__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in sorted(pkgutil.iter_modules(cli_package.__path__), key=lambda m: m.name):
        if module.name in _NOT_SUBCOMMANDS or module.name.startswith("_"):
            continue
        importlib.import_module(f"{cli_package.__name__}.{module.name}").register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit code."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args = parser.parse_args(args_list)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        with terminate_as_interrupt():
            return int(args.func(args) or 0)
    except Interrupted as error:
        print(f"garmentfw: interrupted: {error}", file=sys.stderr)
        return error.exit_code
    except GarmentfwError as error:
        print(f"garmentfw: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as stop:
        name = str(stop) or "SIGINT"
        print(f"garmentfw: interrupted ({name})", file=sys.stderr)
        return EXIT_CODES.get(name, 130)


if __name__ == "__main__":
    sys.exit(main())
