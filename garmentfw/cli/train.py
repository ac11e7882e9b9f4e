"""``garmentfw train [train=NAME] KEY=VALUE ...``: train the recipe's policy (Hydra app).

The default recipe with the training settings of the ``train`` group option ``NAME``
(``recipes/train/`` and the plugins' ``recipes/train/``; default: the option named like the
recipe's policy choice, ``policy=NAME`` or the recipe's own) and the overrides; checked in one
line before anything runs.
"""

from __future__ import annotations

import argparse
import shlex
from pathlib import Path

import yaml
from omegaconf import DictConfig

from garmentfw.cli.run import check_before_running, hydra_job
from garmentfw.config.recipes import DEFAULT_RECIPE, find_recipe
from garmentfw.errors import ConfigError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``train`` subcommand."""
    parser = subparsers.add_parser(
        "train",
        help="train a learned policy (train=NAME; KEY=VALUE overrides)",
        description="Train the recipe's policy on rollout workers with the settings of "
        "the train group option NAME (train=NAME; default: the option named like the policy "
        "chosen, policy=NAME or the recipe's; garmentfw recipes lists them). The run directory holds "
        "config.yaml, run.json, train_log.jsonl, checkpoints/ (latest: resumable; final: for "
        "policy.checkpoint=...), episodes/ and tensorboard/. Example: garmentfw train "
        "train.env_steps=200 num_workers=1; resume: garmentfw train train.resume_from=RUN_DIR.",
    )
    parser.add_argument("--recipe", default=DEFAULT_RECIPE,
                        help="whole recipe to start from (default: the default recipe)")
    parser.add_argument("-m", "--multirun", action="store_true",
                        help="sweep over comma-separated values (one training run each)")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides KEY=VALUE")
    parser.set_defaults(func=_train)


def training_overrides(overrides: list[str], recipe: str = DEFAULT_RECIPE) -> list[str]:
    """``train=NAME`` as the group selection ``+train=NAME``, then the rest.

    Without ``train=NAME`` the name is the policy choice: the last ``policy=NAME`` override, else
    the recipe's own ``policy`` default.

    Raises:
        ConfigError: No ``train=NAME`` and no policy chosen to name it after.

    """
    chosen = [o for o in overrides if o.startswith(("train=", "+train="))]
    rest = [o for o in overrides if o not in chosen]
    name = chosen[-1].split("=", 1)[1] if chosen else _policy_choice(rest, recipe)
    return [f"+train={name}", *rest]


def _policy_choice(overrides: list[str], recipe: str) -> str:
    picked = [o.split("=", 1)[1] for o in overrides if o.lstrip("+").startswith("policy=")]
    if picked:
        return picked[-1]
    source = find_recipe(recipe)
    text = (source.folder / f"{source.name}.yaml").read_text()
    for entry in (yaml.safe_load(text) or {}).get("defaults", []):
        if isinstance(entry, dict) and "policy" in entry:
            return str(entry["policy"])
    raise ConfigError(f"{source.label} chooses no policy: give train=NAME "
                      "(`garmentfw recipes` lists the train options)")


def resume_command(overrides: list[str], run_dir: Path, recipe: str = DEFAULT_RECIPE) -> str:
    """The ``garmentfw train`` command that continues the run in ``run_dir`` in a new folder."""
    kept = [o for o in overrides
            if not o.lstrip("+~").startswith(("train.resume_from=", "hydra.run.dir="))]
    folder = run_dir.with_name(f"{run_dir.name}-resumed")
    parts = ["garmentfw", "train", *([f"--recipe={recipe}"] if recipe != DEFAULT_RECIPE else []),
             *kept, f"train.resume_from={run_dir}", f"hydra.run.dir={folder}"]
    return " ".join(shlex.quote(part) for part in parts)


def _train(args: argparse.Namespace) -> int:
    from garmentfw.errors import Interrupted
    from garmentfw.learning.train import train

    overrides = training_overrides(list(args.overrides), args.recipe)

    def job(cfg: DictConfig, run_dir: Path) -> None:
        try:
            result = train(cfg, run_dir)
        except Interrupted as stop:
            head = str(stop).split("; resume", 1)[0]
            command = resume_command(list(args.overrides), run_dir, args.recipe)
            raise Interrupted(f"{head}; resume: {command}", exit_code=stop.exit_code) from None
        done = result["progress"]
        print(f"run directory: {run_dir} ({done['env_steps']} env steps, {done['updates']} "
              f"updates; checkpoint {result['checkpoint']})")

    check_before_running(args.recipe, overrides, multirun=args.multirun)
    return hydra_job(args.recipe, overrides, job, multirun=args.multirun, prog="garmentfw train")
