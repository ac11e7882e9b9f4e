"""Where the recipes live and how overrides are composed and checked.

Composition errors from Hydra are turned into one-line :class:`ConfigError` messages that name
the group or field and what to do.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import yaml
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import ConfigCompositionException, MissingConfigException, OverrideParseException
from omegaconf import DictConfig, OmegaConf

from garmentfw.config.checks import check_recipe
from garmentfw.config.store import register_configs
from garmentfw.errors import ConfigError
from garmentfw.registry import ComponentKind

__all__ = [
    "DEFAULT_RECIPE",
    "RecipeSource",
    "compose_recipe",
    "find_recipe",
    "list_recipes",
    "plugin_recipe_dirs",
    "recipes_dir",
    "single_run_overrides",
    "sweep_variants",
]

DEFAULT_RECIPE = "config"
RECIPES_ENV = "GARMENTFW_RECIPES"
_GROUP_NAMES = {k.group: k for k in ComponentKind}
_OMEGACONF_TYPES = {"Integer": "an integer", "Float": "a number", "Boolean": "true or false",
                    "String": "a string"}


@dataclass(frozen=True)
class RecipeSource:
    """Where Hydra finds a whole recipe: a folder and a config name in it."""

    folder: Path
    """Hydra's primary config folder."""
    name: str
    """Config name (the YAML file's stem)."""
    label: str
    """How messages name the recipe: ``recipe 'config'`` or ``recipe file path/to/x.yaml``."""

    @property
    def overrides(self) -> list[str]:
        """Overrides that keep the shipped groups (a recipe folder of its own may hold group options) reachable from elsewhere."""
        shipped = recipes_dir()
        return [] if self.folder == shipped else [f"hydra.searchpath=['file://{shipped}']"]


def recipes_dir() -> Path:
    """The recipe folder: ``$GARMENTFW_RECIPES`` or the checkout's ``recipes/``."""
    configured = os.environ.get(RECIPES_ENV)
    path = Path(configured) if configured else Path(__file__).resolve().parents[2] / "recipes"
    if not (path / f"{DEFAULT_RECIPE}.yaml").is_file():
        raise ConfigError(f"no recipes at {path}; set {RECIPES_ENV} to a folder holding config.yaml")
    return path


def plugin_recipe_dirs() -> list[Path]:
    """The folders of recipe groups that plugins add (``garmentfw_recipe_search_paths``).

    ``pkg://a.b`` is the folder of the importable package ``a.b``, ``file://path`` the path; a
    package that cannot be imported or a folder that does not exist is left out (Hydra skips it too).
    """
    from garmentfw.hooks import plugin_manager

    folders = []
    for paths in plugin_manager().hook.garmentfw_recipe_search_paths():
        for path in paths or ():
            scheme, _, where = str(path).partition("://")
            if scheme == "file":
                folder = Path(where)
            elif scheme == "pkg":
                try:
                    folder = Path(str(resources.files(where.replace("/", "."))))
                except ModuleNotFoundError:
                    continue
            else:
                continue
            if folder.is_dir():
                folders.append(folder)
    return folders


def _recipe_files() -> dict[str, Path]:
    """Whole recipe name -> the folder holding it: the core's, then each plugin's top level."""
    found: dict[str, Path] = {}
    for folder in [recipes_dir(), *plugin_recipe_dirs()]:
        for path in sorted(folder.glob("*.yaml")):
            found.setdefault(path.stem, folder)
    return found


def list_recipes() -> list[str]:
    """Names of the whole recipes (top-level YAML files of the core's and the plugins' recipe folders)."""
    return sorted(_recipe_files())


def find_recipe(recipe: str) -> RecipeSource:
    """The recipe named ``recipe`` (the core's or a plugin's), or the YAML file at the path ``recipe``.

    Raises:
        ConfigError: No such recipe or file.

    """
    if not recipe.endswith((".yaml", ".yml")) and "/" not in recipe and os.sep not in recipe:
        files = _recipe_files()
        if recipe not in files:
            raise ConfigError(f"unknown recipe '{recipe}'; known recipes: {', '.join(sorted(files))}"
                              " (or give the path of a .yaml file)")
        return RecipeSource(files[recipe], recipe, f"recipe '{recipe}'")
    path = Path(recipe).expanduser()
    if path.suffix != ".yaml":
        raise ConfigError(f"recipe file {path} must end in .yaml (Hydra reads no other name)")
    if not path.is_file():
        raise ConfigError(f"recipe file {path} not found; give an existing .yaml file or a recipe "
                          "name (`garmentfw recipes` lists them)")
    return RecipeSource(path.resolve().parent, path.stem, f"recipe file {path}")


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


def sweep_variants(overrides: Sequence[str]) -> list[list[str]]:
    """Single-run override lists that between them use every value of every sweep once.

    The first is :func:`single_run_overrides`; each further one changes one sweep to one of its
    other values, so checking each checks every value a multirun will use (not every product).
    """
    first = single_run_overrides(overrides)
    variants = [first]
    for position, override in enumerate(OverridesParser.create().parse_overrides(list(overrides))):
        if override.is_sweep_override():
            for value in list(override.sweep_string_iterator())[1:]:
                variant = list(first)
                variant[position] = f"{override.get_key_element()}={value}"
                variants.append(variant)
    return variants


def compose_recipe(
    recipe: str = DEFAULT_RECIPE, overrides: Sequence[str] = (), *, return_hydra_config: bool = False
) -> DictConfig:
    """Compose a recipe (a name or a YAML file's path) with overrides and check its values.

    Every top-level key and every component's fields are checked against their declared ranges
    (:mod:`garmentfw.validation`) before anything is built.

    Raises:
        ConfigError: In one line: the recipe, an override, a YAML file or a value is wrong.

    """
    register_configs()
    source = find_recipe(recipe)
    single = single_run_overrides(overrides)
    failure: ConfigCompositionException
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(version_base="1.3", config_dir=str(source.folder), job_name="garmentfw"):
            cfg = compose(config_name=source.name, overrides=[*source.overrides, *single],
                          return_hydra_config=return_hydra_config)
    except MissingConfigException as error:
        raise _unknown_option(error) from None
    except yaml.YAMLError as error:
        raise _invalid_yaml(source, error) from None
    except ConfigCompositionException as error:
        failure = error
    except (ValueError, TypeError) as error:
        first = str(error).strip().splitlines()[0]
        raise ConfigError(f"cannot compose {source.label} with {' '.join(single)}: {first}") from None
    else:
        check_recipe(cfg)
        return cfg
    finally:
        GlobalHydra.instance().clear()
    raise _bad_override(recipe, single, failure) from None


def _invalid_yaml(source: RecipeSource, error: yaml.YAMLError) -> ConfigError:
    where = getattr(error, "problem_mark", None)
    name = str(getattr(where, "name", "") or "")
    blamed = name if Path(name).is_file() else source.label  # the group file, not the recipe
    line = f", line {where.line + 1}" if where is not None else ""
    problem = getattr(error, "problem", None) or type(error).__name__
    return ConfigError(f"{blamed}{line} is not valid YAML: {problem}; fix the file")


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
    wrong_type = _wrong_type(recipe, overrides, text)
    if wrong_type is not None:
        return wrong_type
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
        return ConfigError(f"'{key}' is not a key of {find_recipe(recipe).label}; check the spelling")
    lines = [line.strip() for line in str(error.__cause__ or error).strip().splitlines()]
    detail = next((line for line in lines if line and not line.endswith("while composing config:")), "")
    if not key:
        key = next((o.split("=")[0] for o in overrides if o.split("=")[0] in detail), "")
    if key:
        return ConfigError(f"cannot apply override '{key}': {detail}")
    match = re.search(r"full_key: (\S+)", text)  # a value in the YAML files, not an override
    where = f"{match.group(1)}: " if match else ""
    return ConfigError(f"cannot compose {find_recipe(recipe).label}: {where}{detail}")


def _wrong_type(recipe: str, overrides: list[str], text: str) -> ConfigError | None:
    """``episodes = 'many' is not an integer (...)`` for a value of the wrong type, else None."""
    key = re.search(r"full_key: (\S+)", text)
    converted = re.search(r"Value '(.*?)' of type '\w+' could not be converted to (\w+)", text)
    choice = re.search(r"Invalid value '(.*?)', expected one of \[([^\]]*)\]", text)
    if key is None or (converted is None and choice is None):
        return None
    field = key.group(1)
    if converted is not None:
        value = converted.group(1)
        expected = _OMEGACONF_TYPES.get(converted.group(2), f"of type {converted.group(2)}")
    else:
        assert choice is not None
        value, expected = choice.group(1), f"one of {choice.group(2).lower()}"
    candidates = [o for o in overrides if o.lstrip("+~").split("=")[0] == field]
    given = next((o for o in candidates if o.split("=", 1)[1] == value), None) or next(
        reversed(candidates), None)
    origin = f"the override {given}" if given else find_recipe(recipe).label
    return ConfigError(f"{field} = {value!r} is not {expected} (in {origin})")
