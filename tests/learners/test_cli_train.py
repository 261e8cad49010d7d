"""`mjx-tamp train`: JSON output, resumption, errors as exit codes."""

from __future__ import annotations

import argparse
import json
import shutil

import h5py

from mjx_tamp.cli import train

from tests.learners.tiny import tiny_overrides


def _run(argv):
    parser = argparse.ArgumentParser(prog="mjx-tamp")
    train.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["train", *argv])
    return args.func(args)


def _argv(algo, data, out, epochs):
    sets = [a for kv in tiny_overrides(algo) for a in ("--set", kv)]
    return [algo, "--data", data, "--seeds", "2", "--epochs", str(epochs), "--out", str(out),
            "--checkpoint-every", "1", "--json", "--no-progress", *sets]


def test_train_prints_json_and_resumes(toy_path, tmp_path, capsys):
    assert _run(_argv("bc-rnn", toy_path, tmp_path / "run", 2)) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["epochs"] == 2 and len(record["checkpoints"]) == 2
    assert len(record["final_train_loss_per_seed"]) == 2 and record["final_valid_loss"] > 0
    assert record["resumed_from"] is None
    assert (tmp_path / "run" / "losses.csv").exists() and (tmp_path / "run" / "config.json").exists()
    assert _run(_argv("bc-rnn", toy_path, tmp_path / "run", 3)) == 0
    assert json.loads(capsys.readouterr().out)["resumed_from"] == 2


def test_train_reports_bad_data_with_exit_code_2(toy_path, tmp_path, capsys):
    path = tmp_path / "bad.h5"
    shutil.copy(toy_path, path)
    with h5py.File(path, "r+") as f:
        del f["mask/train"]
    assert _run(_argv("bcq", str(path), tmp_path / "run", 1)) == 2
    assert "mask/train" in capsys.readouterr().err
