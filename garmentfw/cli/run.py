"""``garmentfw run [--recipe NAME|FILE.yaml] [-m] KEY=VALUE ...``: the Hydra app.

Before Hydra starts, the recipe is composed and checked (every sweep value too) and the run
directory checked, so that bad input fails in one line before any episode runs or any folder
is created.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from garmentfw.config.recipes import DEFAULT_RECIPE, compose_recipe, find_recipe, sweep_variants
from garmentfw.errors import GarmentfwError, Interrupted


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
    parser.add_argument("--recipe", default=DEFAULT_RECIPE,
                        help="whole recipe to start from: a name (see `garmentfw recipes`) or the "
                        "path of a .yaml file")
    parser.add_argument("-m", "--multirun", action="store_true", help="sweep over comma-separated values")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides KEY=VALUE")
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    return run_recipe_command(args.recipe, list(args.overrides), multirun=args.multirun)


def run_recipe_command(recipe: str, overrides: list[str], *, multirun: bool = False) -> int:
    """Check, then run the episodes of ``recipe`` with ``overrides`` (``garmentfw run``)."""
    from garmentfw.rollout.runner import run_recipe

    def job(cfg: DictConfig, run_dir: Path) -> None:
        summary = run_recipe(cfg, run_dir)  # run.json says running, then finished or failed
        finals = ", ".join(f"{k} {v['mean']:.3f}" for k, v in summary["final"].items())
        print(f"run directory: {run_dir}" + (f" (final: {finals})" if finals else ""))

    check_before_running(recipe, overrides, multirun=multirun)
    return hydra_job(recipe, overrides, job, multirun=multirun, prog="garmentfw run")


def hydra_job(recipe: str, overrides: list[str], job: Callable[[DictConfig, Path], None], *,
              multirun: bool = False, prog: str = "garmentfw") -> int:
    """Run ``job(cfg, run_dir)`` as a Hydra app on the composed recipe; returns the exit code.

    A :class:`GarmentfwError` inside the job prints one line and exits with 2
    (:class:`~garmentfw.errors.Interrupted`: with its exit code, 130 or 143).
    """
    import hydra
    from hydra.core.hydra_config import HydraConfig

    source = find_recipe(recipe)

    @hydra.main(version_base="1.3", config_path=str(source.folder), config_name=source.name)
    def app(cfg: DictConfig) -> None:
        try:
            job(cfg, Path(HydraConfig.get().runtime.output_dir))
        except Interrupted as error:
            print(f"garmentfw: interrupted: {error}", file=sys.stderr)
            raise SystemExit(error.exit_code) from None
        except GarmentfwError as error:
            print(f"garmentfw: error: {error}", file=sys.stderr)
            raise SystemExit(2) from None

    argv = sys.argv
    sys.argv = [prog, *source.overrides, *overrides, *(["--multirun"] if multirun else [])]
    try:
        app()
    except SystemExit as stop:  # a Hydra job ends by exiting: the code for main() to return
        return stop.code if isinstance(stop.code, int) else int(stop.code is not None)
    finally:
        sys.argv = argv
    return 0


def check_before_running(recipe: str, overrides: list[str], *, multirun: bool = False) -> None:
    """Compose and check the recipe with every sweep value, and check the output folder."""
    from garmentfw.rollout.rundir import check_run_dir

    cfg = compose_recipe(recipe, overrides, return_hydra_config=True)
    for variant in sweep_variants(overrides)[1:] if multirun else ():
        compose_recipe(recipe, variant)
    key = "hydra.sweep.dir" if multirun else "hydra.run.dir"
    check_run_dir(Path(str(OmegaConf.select(cfg, key))), hint=f"choose another with {key}=<folder>")
