"""APS-Net's epsilon schedule: 1 at the start, halved every 5,000 steps."""

from __future__ import annotations

import json

import pytest

from garmentfw.errors import ConfigError
from garmentfw.learning import EpsilonSchedule


def test_paper_defaults_halve_every_five_thousand_steps():
    schedule = EpsilonSchedule()
    assert [schedule.value(s) for s in (0, 5000, 10000)] == [1.0, 0.5, 0.25]
    assert schedule.value(2500) == pytest.approx(2 ** -0.5)
    assert schedule.value(-10) == 1.0


def test_floor_bounds_epsilon_from_below():
    schedule = EpsilonSchedule(start=0.8, half_life_steps=100, floor=0.1)
    assert schedule.value(100) == pytest.approx(0.4)
    assert schedule.value(10_000) == 0.1


def test_state_is_json_and_round_trips():
    schedule = EpsilonSchedule(start=0.9, half_life_steps=250.0, floor=0.05)
    state = json.loads(json.dumps(schedule.state_dict()))
    assert EpsilonSchedule.from_state_dict(state) == schedule


@pytest.mark.parametrize(("fields", "message"), [
    ({"half_life_steps": 0.0}, "half_life_steps = 0.0 is out of range"),
    ({"start": 1.5}, "start = 1.5 is out of range"),
    ({"start": 0.2, "floor": 0.3}, "must not exceed start"),
])
def test_bad_fields_are_config_errors(fields, message):
    with pytest.raises(ConfigError, match=message):
        EpsilonSchedule(**fields)


def test_a_state_with_unknown_fields_is_refused():
    with pytest.raises(ConfigError, match="needs exactly"):
        EpsilonSchedule.from_state_dict({"start": 1.0, "half_life": 5000.0, "floor": 0.0})
