"""Experiment 1's figure from success.csv files of several runs (experiments/replot.py)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from experiments import replot as replot_module
from experiments.exp1 import SUCCESS_COLUMNS
from experiments.replot import read_success, replot
from mjx_tamp.errors import MjxTampError


def _write(path, rows, columns=SUCCESS_COLUMNS):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerows(rows)
    return str(path)


def _rows(name, algo, demos, epochs, seeds, rate):
    return [(name, algo, demos, e, s, rate(e, s)) for e in epochs for s in range(seeds)]


@pytest.fixture
def files(tmp_path):
    a = _write(tmp_path / "a.csv", _rows("IL100", "bc-rnn", 100, [50, 100], 3, lambda e, s: e / 200 + s / 100)
               + _rows("ORL100", "bcq", 100, [50, 100, 150], 3, lambda e, s: 0.5))
    b = _write(tmp_path / "b.csv", _rows("IL100", "bc-rnn", 100, [50], 3, lambda e, s: 0.1)
               + _rows("IL1k", "bc-rnn", 1000, [50, 100, 150], 2, lambda e, s: 0.9))
    return a, b


def test_rates_come_back_by_epoch_and_seed(files):
    curves = read_success(files[0])
    algo, epochs, rates = curves["IL100"]
    assert (algo, epochs) == ("bc-rnn", [50, 100])
    np.testing.assert_allclose(rates, [[0.25, 0.26, 0.27], [0.5, 0.51, 0.52]])
    assert set(read_success(files[1] + ":IL1k")) == {"IL1k"}


def test_figure_marks_lines_that_stop_early(files, tmp_path, monkeypatch):
    seen = {}
    monkeypatch.setattr(replot_module, "plot_success",
                        lambda out, lines, baselines, title: seen.update(lines=lines, baselines=baselines, title=title))
    replot([files[0], files[1] + ":IL1k"], tmp_path / "f.png", {"scripted": 0.95}, epochs=150)
    assert set(seen["lines"]) == {"IL100 (to epoch 100)", "ORL100", "IL1k"}
    algo, epochs, stats = seen["lines"]["IL100 (to epoch 100)"]
    np.testing.assert_allclose(stats[:, 0], [0.26, 0.51])  # the median over seeds
    assert "2/3 seeds" in seen["title"] and seen["baselines"] == {"scripted": 0.95}


def test_png_is_written(files, tmp_path):
    out = replot([files[0]], tmp_path / "f.png", {"scripted": 0.95}, epochs=100)
    assert out.stat().st_size > 10_000


@pytest.mark.parametrize("case, message", [
    ("duplicate", "IL100 is in"),
    ("absent", "holds no configuration IL10k; it holds IL100, ORL100"),
    ("columns", "expected"),
    ("holes", "lacks some seed"),
    ("twice", "IL100 has two rows for epoch 50, seed 0"),
])
def test_bad_input_is_named(files, tmp_path, case, message):
    specs = {
        "duplicate": files,
        "absent": [files[0] + ":IL10k"],
        "columns": [_write(tmp_path / "c.csv", [("IL100", 50, 0.5)], ("config", "epoch", "success_rate"))],
        "holes": [_write(tmp_path / "h.csv", _rows("IL100", "bc-rnn", 100, [50, 100], 2, lambda e, s: 0.5)[:-1])],
        "twice": [_write(tmp_path / "t.csv", _rows("IL100", "bc-rnn", 100, [50], 2, lambda e, s: 0.5) * 2)],
    }[case]
    with pytest.raises(MjxTampError, match=message):
        replot(specs, tmp_path / "f.png", {}, epochs=100)


def test_command_line_takes_baselines(files, tmp_path, capsys):
    replot_module.main([files[0], "--out", str(tmp_path / "f.png"), "--baseline", "scripted push=0.95", "--epochs", "100"])
    assert capsys.readouterr().out.strip() == str(tmp_path / "f.png")
    with pytest.raises(SystemExit):
        replot_module.main([files[0], "--out", str(tmp_path / "g.png"), "--baseline", "0.95"])
    assert "NAME=RATE" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        replot_module.main([*files, "--out", str(tmp_path / "h.png")])
    assert "IL100 is in" in capsys.readouterr().err
