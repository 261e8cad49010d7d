"""Host training loop: checkpoints round trip, interrupted runs resume, NaN losses stop training."""

from __future__ import annotations

import csv
import dataclasses
import shutil

import h5py
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from learners import LearnerError, NonFiniteLossError, fit, load_checkpoint, load_dataset, registry
from learners.bc_rnn import BCRNNConfig, make

from tests.learners.tiny import tiny_config


def _assert_trees_equal(a, b):
    jax.tree.map(np.testing.assert_array_equal, a, b)


@pytest.mark.parametrize("algo", ["bc-rnn", "bcq"])
def test_checkpoint_round_trip(toy_path, tmp_path, algo):
    config = tiny_config(algo, toy_path, seeds=2, epochs=2, checkpoint_every=1)
    result = fit(config, tmp_path / "run", progress=False)
    assert [p.rsplit("/", 1)[1] for p in result.checkpoints] == ["1", "2"]
    restored = load_checkpoint(tmp_path / "run")
    assert restored.epoch == 2 and restored.config == config
    _assert_trees_equal(restored.state, result.state)
    norm = load_dataset(config.data).norm
    _assert_trees_equal(jax.tree.map(lambda x: x[0], restored.state.norm), norm)
    params = restored.policy_params()
    assert jax.tree.leaves(params)[0].shape[0] == 2
    earlier = load_checkpoint(tmp_path / "run", epoch=1)
    assert not np.array_equal(jax.tree.leaves(earlier.state)[0], jax.tree.leaves(restored.state)[0])
    assert (tmp_path / "run" / "config.json").exists()


class Interrupt(Exception):
    pass


def _stop_at(epoch):
    def on_epoch(e, metrics):
        if e == epoch:
            raise Interrupt
    return on_epoch


def test_killed_training_resumes_from_the_last_checkpoint(toy_path, tmp_path):
    config = tiny_config("bc-rnn", toy_path, seeds=2, epochs=4, checkpoint_every=2)
    with pytest.raises(Interrupt):
        fit(config, tmp_path / "run", progress=False, on_epoch=_stop_at(3))
    assert load_checkpoint(tmp_path / "run").epoch == 2
    resumed = fit(config, tmp_path / "run", progress=False)
    straight = fit(config, tmp_path / "straight", progress=False)
    assert resumed.resumed_from == 2 and straight.resumed_from is None
    _assert_trees_equal(resumed.state, straight.state)
    assert resumed.final_train_loss == straight.final_train_loss
    with open(tmp_path / "run" / "losses.csv") as f:
        rows = [(int(r["epoch"]), int(r["seed"])) for r in csv.DictReader(f)]
    assert rows == [(e, s) for e in range(1, 5) for s in range(2)]
    # An extended run continues; a different configuration is refused.
    longer = fit(dataclasses.replace(config, epochs=5), tmp_path / "run", progress=False)
    assert longer.resumed_from == 4 and longer.epochs == 5
    with pytest.raises(LearnerError, match="different configuration.*seeds"):
        fit(dataclasses.replace(config, seeds=3), tmp_path / "run", progress=False)


def _nan_from_step(first_bad_step):
    def factory(config, action_dim):
        learner = make(config, action_dim)

        def update(state, batch):
            new, metrics = learner.update(state, batch)
            return new, {"loss": jnp.where(state.step >= first_bad_step, jnp.nan, metrics["loss"])}

        return dataclasses.replace(learner, update=update)

    return factory


def test_nan_loss_stops_and_keeps_the_last_good_checkpoint(toy_path, tmp_path, monkeypatch):
    config = tiny_config("bc-rnn", toy_path, seeds=2, epochs=5, checkpoint_every=2)
    steps = config.steps_per_epoch
    monkeypatch.setitem(registry.ALGORITHMS, "bc-rnn", (BCRNNConfig, _nan_from_step(2 * steps + 5)))
    with pytest.raises(NonFiniteLossError, match="epoch 3 for seeds \\[0, 1\\]") as err:
        fit(config, tmp_path / "run", progress=False)
    assert err.value.epoch == 3 and err.value.last_checkpoint.endswith("checkpoints/2")
    assert load_checkpoint(tmp_path / "run").epoch == 2


def test_bad_dataset_fails_before_training(toy_path, tmp_path):
    path = tmp_path / "nan.h5"
    shutil.copy(toy_path, path)
    with h5py.File(path, "r+") as f:
        f["data/demo_0/obs/eef_pos"][0, 0] = np.nan
    with pytest.raises(LearnerError, match="NaN"):
        fit(tiny_config("bc-rnn", str(path)), tmp_path / "run", progress=False)
    assert not (tmp_path / "run").exists()
