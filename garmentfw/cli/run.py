"""``garmentfw run [--recipe NAME] [-m] KEY=VALUE ...``: the Hydra app."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from garmentfw.config.recipes import DEFAULT_RECIPE, compose_recipe, recipes_dir
from garmentfw.errors import GarmentfwError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``run`` subcommand."""
    parser = subparsers.add_parser(
        "run",
        help="run a recipe (Hydra overrides: policy=scripted seed=3; -m seed=0,1,2 sweeps)",
        description="Compose a recipe with Hydra overrides and run its episodes. The run "
        "directory (printed at the end) holds config.yaml, run.json, metrics.json, episodes/ "
        "and snapshots/. Example: garmentfw run policy=random episodes=3; "
        "garmentfw run -m seed=0,1,2 hydra/launcher=joblib.",
    )
    parser.add_argument("--recipe", default=DEFAULT_RECIPE, help="whole recipe to start from (see `garmentfw recipes`)")
    parser.add_argument("-m", "--multirun", action="store_true", help="sweep over comma-separated values")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides KEY=VALUE")
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    import hydra
    from hydra.core.hydra_config import HydraConfig
    from omegaconf import DictConfig

    from garmentfw.rollout.runner import run_recipe

    compose_recipe(args.recipe, args.overrides)  # fail early, in one line, on a bad recipe

    @hydra.main(version_base="1.3", config_path=str(recipes_dir()), config_name=args.recipe)
    def app(cfg: DictConfig) -> None:
        run_dir = Path(HydraConfig.get().runtime.output_dir)
        try:
            summary = run_recipe(cfg, run_dir)
        except GarmentfwError as error:
            print(f"garmentfw: error: {error}", file=sys.stderr)
            raise SystemExit(2) from None
        finals = ", ".join(f"{k} {v['mean']:.3f}" for k, v in summary["final"].items())
        print(f"run directory: {run_dir}" + (f" (final: {finals})" if finals else ""))

    argv = sys.argv
    sys.argv = ["garmentfw run", *args.overrides, *(["--multirun"] if args.multirun else [])]
    try:
        app()
    finally:
        sys.argv = argv
    return 0
