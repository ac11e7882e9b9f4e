"""``garmentfw eval KEY=VALUE ...``: evaluate a policy on a stored held-out test set.

The ``eval`` recipe (every one of the 50 stored tasks of ``task.category`` once, in order, 10
decisions each) with the overrides: ``garmentfw run --recipe eval`` under a shorter name.
"""

from __future__ import annotations

import argparse

from garmentfw.cli import run


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``eval`` subcommand."""
    parser = subparsers.add_parser(
        "eval",
        help="evaluate a policy on the stored test tasks (policy=apsnet policy.checkpoint=...)",
        description="Run the eval recipe: the 50 stored hard test tasks of task.category, each "
        "once, in order, max_steps decisions each; metrics.json holds means with 95 % "
        "intervals. Example: garmentfw eval policy=apsnet "
        "policy.checkpoint=cpu num_workers=2.",
    )
    parser.add_argument("-m", "--multirun", action="store_true", help="sweep over comma-separated values")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides KEY=VALUE")
    parser.set_defaults(func=_eval)


def _eval(args: argparse.Namespace) -> int:
    return run.run_recipe_command("eval", list(args.overrides), multirun=args.multirun)
