"""`garmentfw bench cloth`: its fields; without the bench extra one line names the pip command."""

from __future__ import annotations

import importlib.util
import json

import pytest

from garmentfw.cli.main import main


@pytest.fixture
def without_newton(monkeypatch):
    """Newton and Warp look uninstalled, whether or not they are."""
    real = importlib.util.find_spec

    def find_spec(name, *args, **kwargs):
        return None if name.partition(".")[0] in ("newton", "warp") else real(name, *args, **kwargs)

    monkeypatch.setattr(importlib.util, "find_spec", find_spec)


@pytest.mark.parametrize(("argv", "alternative"), [
    (["bench", "cloth"], True), (["bench", "cloth", "--json"], True),
    (["bench", "cloth", "--fidelity"], False),
])
def test_missing_peer_is_one_line_with_the_pip_command(without_newton, capsys, argv, alternative):
    assert main(argv) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert captured.out == "" and "\n" not in err and "Traceback" not in err
    assert err.startswith("garmentfw: error: ")
    assert "needs newton and warp" in err
    assert "-m pip install 'newton==1.8.0'" in err  # the extra's pin, read from the metadata
    assert ("--no-peer" in err) == alternative


def test_no_peer_runs_without_the_extra(without_newton, capsys):
    assert main(["bench", "cloth", "--no-peer", "--substeps", "20", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["substeps_per_s"] > 0 and "ratio" not in result


def test_bench_cloth_speed_reports_fields() -> None:
    from garmentfw_sapien_cloth.bench.cloth import speed

    out = speed(substeps=20, peer=False)
    assert out["particles"] > 1500 and out["substeps_per_s"] > 0
