import pytest

from garmentfw.cli.train import resume_command, training_overrides
from garmentfw.errors import ConfigError


def test_the_train_option_defaults_to_the_policy_chosen(tmp_path):
    assert training_overrides(["train=x", "seed=1"]) == ["+train=x", "seed=1"]
    assert training_overrides(["policy=flingbot_cpu"]) == ["+train=flingbot_cpu", "policy=flingbot_cpu"]
    # no policy override: the default recipe's own policy default
    import yaml

    from garmentfw.config.recipes import find_recipe

    source = find_recipe("config")
    defaults = yaml.safe_load((source.folder / "config.yaml").read_text())["defaults"]
    policy = next(entry["policy"] for entry in defaults if isinstance(entry, dict) and "policy" in entry)
    assert training_overrides(["seed=2"]) == [f"+train={policy}", "seed=2"]
    bare = tmp_path / "bare.yaml"
    bare.write_text("defaults:\n  - garmentfw_run_schema\n  - _self_\n")
    with pytest.raises(ConfigError, match="chooses no policy: give train=NAME"):
        training_overrides([], str(bare))


def test_the_resume_command_keeps_the_overrides_and_names_a_new_folder(tmp_path):
    command = resume_command(["train=x", "train.resume_from=old", "seed=3"], tmp_path / "run")
    assert command == f"garmentfw train train=x seed=3 train.resume_from={tmp_path / 'run'} " \
                      f"hydra.run.dir={tmp_path / 'run-resumed'}"
