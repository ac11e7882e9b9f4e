"""``garmentfw recipes``: the whole recipes and the options of every config group."""

from __future__ import annotations

import argparse
import json

from garmentfw import registry
from garmentfw.config.recipes import list_recipes, plugin_recipe_dirs, recipes_dir
from garmentfw.config.store import SELECTABLE


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``recipes`` subcommand."""
    parser = subparsers.add_parser(
        "recipes", help="list recipes and config groups",
        description="List the whole recipes (garmentfw run --recipe NAME; a YAML file's path works "
        "too) and, for each config "
        "group, the options selectable with GROUP=NAME (YAML files and registered components).",
    )
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.set_defaults(func=_run)


def groups() -> dict[str, list[str]]:
    """Group -> option names (YAML in recipes/ and the plugins' recipe folders, and every registered component)."""
    found: dict[str, set[str]] = {}
    for root in [recipes_dir(), *plugin_recipe_dirs()]:
        folders = [p for p in root.iterdir() if p.is_dir() and p.name not in ("hydra", "__pycache__")]
        folders += [p for p in (root / "hydra").glob("*") if p.is_dir()]  # hydra/launcher options
        for folder in sorted(folders):
            group = folder.relative_to(root).as_posix()
            found.setdefault(group, set()).update(p.stem for p in folder.glob("*.yaml"))
    for kind in SELECTABLE:
        found.setdefault(kind.group, set()).update(registry.components(kind))
    return {group: sorted(names) for group, names in sorted(found.items())}


def _run(args: argparse.Namespace) -> int:
    recipes, options = list_recipes(), groups()
    if args.json:
        print(json.dumps({"recipes": recipes, "groups": options}, indent=2))
        return 0
    print("recipes (garmentfw run --recipe NAME, or --recipe PATH.yaml): " + ", ".join(recipes))
    for group, names in options.items():
        print(f"  {group:15s} {', '.join(names) or '(none)'}")
    return 0
