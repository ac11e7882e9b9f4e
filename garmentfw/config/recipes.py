"""Where the recipes live and how overrides are composed and checked.

Composition errors from Hydra are turned into one-line :class:`ConfigError` messages that name
the group or field and what to do.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path

import yaml
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import ConfigCompositionException, MissingConfigException, OverrideParseException
from omegaconf import DictConfig, OmegaConf

from garmentfw.config.store import register_configs
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind

__all__ = ["DEFAULT_RECIPE", "compose_recipe", "list_recipes", "recipes_dir", "single_run_overrides"]

DEFAULT_RECIPE = "config"
RECIPES_ENV = "GARMENTFW_RECIPES"
_GROUP_NAMES = {k.group: k for k in ComponentKind}


def recipes_dir() -> Path:
    """The recipe folder: ``$GARMENTFW_RECIPES`` or the checkout's ``recipes/``."""
    configured = os.environ.get(RECIPES_ENV)
    path = Path(configured) if configured else Path(__file__).resolve().parents[2] / "recipes"
    if not (path / f"{DEFAULT_RECIPE}.yaml").is_file():
        raise ConfigError(f"no recipes at {path}; set {RECIPES_ENV} to a folder holding config.yaml")
    return path


def list_recipes() -> list[str]:
    """Names of the whole recipes (top-level YAML files)."""
    return sorted(p.stem for p in recipes_dir().glob("*.yaml"))


def single_run_overrides(overrides: Sequence[str]) -> list[str]:
    """The overrides with every sweep replaced by its first value (for validation)."""
    parser = OverridesParser.create()
    try:
        parsed = parser.parse_overrides(list(overrides))
    except OverrideParseException as error:
        first = str(error).strip().splitlines()[0]
        raise ConfigError(f"malformed override: {first}; write key=value (e.g. policy=random seed=3)") from None
    single = []
    for override, text in zip(parsed, overrides, strict=True):
        if not override.key_or_group.strip("+~"):
            raise ConfigError(f"malformed override '{text}': it names no key; write key=value")
        if override.is_sweep_override():
            values = list(override.sweep_string_iterator())
            single.append(f"{override.get_key_element()}={values[0]}")
        else:
            single.append(text)
    return single


def compose_recipe(recipe: str = DEFAULT_RECIPE, overrides: Sequence[str] = ()) -> DictConfig:
    """Compose a recipe with overrides, turning Hydra's errors into one-line ConfigErrors."""
    register_configs()
    if recipe not in list_recipes():
        raise ConfigError(f"unknown recipe '{recipe}'; known recipes: {', '.join(list_recipes())}")
    single = single_run_overrides(overrides)
    failure: ConfigCompositionException
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(version_base="1.3", config_dir=str(recipes_dir()), job_name="garmentfw"):
            return compose(config_name=recipe, overrides=single)
    except MissingConfigException as error:
        raise _unknown_option(error) from None
    except yaml.YAMLError as error:
        where = getattr(error, "problem_mark", None)
        line = f" (line {where.line + 1})" if where is not None else ""
        problem = getattr(error, "problem", None) or type(error).__name__
        raise ConfigError(f"recipe '{recipe}' is not valid YAML{line}: {problem}; fix the file") from None
    except ConfigCompositionException as error:
        failure = error
    except (ValueError, TypeError) as error:
        first = str(error).strip().splitlines()[0]
        raise ConfigError(f"cannot compose recipe '{recipe}' with {' '.join(single)}: {first}") from None
    finally:
        GlobalHydra.instance().clear()
    raise _bad_override(recipe, single, failure) from None


def _unknown_option(error: MissingConfigException) -> ConfigError:
    text = str(error)
    match = re.search(r"Could not find '([^']+)/([^'/]*)'", text)
    if not match:
        return ConfigError(text.strip().splitlines()[0])
    group, name = match.group(1).split("@")[0], match.group(2)
    options = error.options or re.findall(r"^\t(\S+)$", text, flags=re.M)
    kind = _GROUP_NAMES.get(group)
    what = kind.singular if kind else f"option of group '{group}'"
    plural = kind.plural if kind else "options"
    known = ", ".join(sorted(options or [])) or "none"
    head = f"'{group}=' names no {what}" if not name else f"unknown {what} '{name}'"
    return ConfigError(f"{head}; known {plural}: {known}"
                       " (install the plugin that provides it; `garmentfw plugins` lists them)")


def _bad_override(recipe: str, overrides: list[str], error: ConfigCompositionException) -> ConfigError:
    text = f"{error} {error.__cause__ or ''}"
    match = re.search(r"Could not override '([^']+)'", text)
    key = match.group(1) if match else ""
    if key and ("not in struct" in text or re.search(r"Key '[^']+' not in", text)):
        parent, _, field = key.rpartition(".")
        rest = [o for o in overrides if not o.lstrip("+~").startswith(f"{key}=")]
        try:
            base = compose_recipe(recipe, rest) if rest != overrides else None
        except ConfigError:
            base = None
        node = OmegaConf.select(base, parent) if base is not None and parent else None
        if isinstance(node, DictConfig):
            name = node.get("name", parent)
            fields = ", ".join(str(k) for k in node if k != "name") or "none"
            return ConfigError(f"'{field}' is not a field of {parent} '{name}'; its fields: {fields}")
        return ConfigError(f"'{key}' is not a key of recipe '{recipe}'; check the spelling")
    cause = str(error.__cause__ or error).strip().splitlines()
    detail = cause[0] if cause else ""
    if not key:
        key = next((o.split("=")[0] for o in overrides if o.split("=")[0] in detail), "")
    match = re.search(r"full_key: (\S+)", str(error.__cause__ or ""))
    key = key or (match.group(1) if match else " ".join(overrides))
    return ConfigError(f"cannot apply override '{key}': {detail}")
