"""Seeds trained together with vmap give the same results as each seed trained alone."""

from __future__ import annotations

import dataclasses

import jax
import numpy as np
import pytest

from learners import load_dataset, make_train, seed_keys

from tests.learners.tiny import tiny_config, train_epochs

EPOCHS = 2


@pytest.mark.parametrize("algo", ["bc-rnn", "bcq"])
def test_vmapped_seeds_equal_sequential_runs(toy_path, algo):
    config = tiny_config(algo, toy_path, seeds=2, epochs=EPOCHS)
    ds = load_dataset(config.data, config.algo.needs_next_obs)
    together, metrics = train_epochs(config, ds, EPOCHS)  # host loop: seeds vmapped
    keys = seed_keys(config)
    alone = jax.jit(make_train(dataclasses.replace(config, seeds=1), ds))  # whole run in one program
    for seed in range(config.seeds):
        runners, alone_metrics = alone(keys[seed:seed + 1], ds.data)
        jax.tree.map(lambda a, b: np.testing.assert_allclose(a[seed], b[0], rtol=2e-5, atol=2e-6),
                     together, runners)
        for name in metrics:
            np.testing.assert_allclose(metrics[name][:, seed], alone_metrics[name][:, 0], rtol=2e-5, atol=2e-6)
    # ... and different seeds give different networks and losses.
    first_leaf = jax.tree.leaves(together.state)[0]
    assert not np.allclose(first_leaf[0], first_leaf[1])
    assert metrics["train/loss"][-1, 0] != metrics["train/loss"][-1, 1]
