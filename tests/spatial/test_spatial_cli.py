from garmentfw.cli.main import main


def test_spatial_show_writes_a_png(tmp_path, capsys):
    out = tmp_path / "figure.png"
    assert main(["spatial", "show", "--out", str(out), "--transforms", "cloth_funnels"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000
    printed = capsys.readouterr().out
    assert printed.startswith(f"wrote {out}: ") and "transform" in printed


def test_spatial_show_rejects_unknown_names(tmp_path, capsys):
    assert main(["spatial", "show", "--out", str(tmp_path / "x.png"), "--category", "hat"]) == 2
    assert "unknown garment category 'hat'" in capsys.readouterr().err
    assert main(["spatial", "show", "--out", str(tmp_path / "x.png"), "--transforms", "nope"]) == 2
    assert "known: apsnet" in capsys.readouterr().err
