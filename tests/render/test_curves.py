"""Curve PNGs: training losses (median and band over seeds), evaluation success vs checkpoint."""

import numpy as np
import pytest
from PIL import Image

from learners import fit
from learners.curves import plot_history, read_history
from learners.history import History
from mjx_tamp.evaluate.results import Evaluation
from mjx_tamp.evaluate.rollout import EpisodeResults
from tests.learners.tiny import tiny_config


def _history(path, epochs=3, seeds=2):
    history = History(path)
    for epoch in range(1, epochs + 1):
        history.append(epoch, {"train/loss": np.arange(seeds) + 1.0 / epoch, "valid/loss": np.full(seeds, 2.0 / epoch)})
    return path


def test_history_reads_back_per_epoch_and_seed(tmp_path):
    epochs, columns = read_history(_history(tmp_path / "losses.csv"))
    np.testing.assert_array_equal(epochs, [1, 2, 3])
    assert columns["train_loss"].shape == (3, 2)
    np.testing.assert_allclose(columns["train_loss"][:, 1], 1 + 1 / np.arange(1, 4))


def test_loss_png_is_drawn_and_missing_columns_are_left_out(tmp_path):
    path = plot_history(_history(tmp_path / "losses.csv"), tmp_path / "losses.png",
                        {"loss": ("train_loss", "valid_loss"), "other": ("no_such_column",)})
    image = Image.open(path)
    assert image.format == "PNG" and image.size == (600, 360), "one panel (the other has no data)"
    assert np.asarray(image.convert("L")).std() > 5
    assert not list(tmp_path.glob("*.tmp.png"))
    (tmp_path / "empty.csv").write_text("")
    assert plot_history(tmp_path / "empty.csv", tmp_path / "empty.png", {"loss": ("train_loss",)}) is None


def test_success_png_beside_the_evaluation_files(tmp_path):
    rng = np.random.default_rng(0)
    shape = (2 * 3, 4)  # 2 checkpoints × 3 seeds, 4 instances
    episodes = EpisodeResults(reached=rng.random(shape) < 0.5, steps=np.full(shape, 10),
                              final_distance_m=rng.random(shape), final_success=rng.random(shape) < 0.5,
                              failed=np.zeros(shape, bool))
    evaluation = Evaluation.from_episodes("bc-rnn", [50, 100], 3, episodes)
    csv_path, _ = evaluation.write(tmp_path)
    png = evaluation.plot(tmp_path)
    assert png.parent == csv_path.parent and png.name == "bc-rnn_success.png"
    assert Image.open(png).format == "PNG"


def test_training_redraws_the_loss_png_at_each_checkpoint(tmp_path, toy_path):
    run = tmp_path / "run"
    fit(tiny_config("bc-rnn", toy_path, seeds=2, epochs=1, checkpoint_every=1), run, progress=False)
    first = (run / "losses.png").read_bytes()
    fit(tiny_config("bc-rnn", toy_path, seeds=2, epochs=2, checkpoint_every=1), run, progress=False)  # resumes
    assert (run / "losses.png").read_bytes() != first, "epoch 2 was added to the plot"
