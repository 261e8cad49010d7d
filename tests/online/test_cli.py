"""`mjx-tamp train tqc`: argument errors exit with code 2 before anything compiles."""

from __future__ import annotations

from mjx_tamp.cli import main


def test_tqc_needs_an_instance_file(tmp_path, capsys):
    assert main(["train", "tqc", "--out", str(tmp_path / "run")]) == 2
    assert "--instances" in capsys.readouterr().err
    assert main(["train", "tqc", "--instances", str(tmp_path / "missing.npz"), "--out", str(tmp_path / "run")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_tqc_reports_bad_settings(tmp_path, capsys):
    argv = ["train", "tqc", "--instances", "x.npz", "--out", str(tmp_path / "run"), "--episodes", "150"]
    assert main(argv) == 2
    assert "multiple of envs" in capsys.readouterr().err


def test_offline_learners_still_need_data(tmp_path, capsys):
    assert main(["train", "bcq", "--out", str(tmp_path / "run")]) == 2
    assert "--data" in capsys.readouterr().err
