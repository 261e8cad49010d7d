"""BC-RNN learns the toy push policy; acting step by step reproduces the training forward pass."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from learners import load_dataset, make_learner
from learners.train import spec_of

from tests.learners.tiny import tiny_config, train_epochs


def test_reaches_low_loss_on_the_goal_reaching_toy(toy_path):
    config = tiny_config("bc-rnn", toy_path, seeds=2)
    ds = load_dataset(config.data, next_obs=False)
    _, metrics = train_epochs(config, ds, epochs=40)  # 800 gradient steps
    train, valid = metrics["train/loss"], metrics["valid/loss"]
    constant_mse = float(np.asarray(ds.data.actions).var(0).mean())  # loss of the best constant
    assert np.isfinite(train).all() and np.isfinite(valid).all()
    assert (train[-1] < 0.05 * constant_mse).all()
    assert (valid[-5:].mean(0) < 0.25 * constant_mse).all()  # 3 validation demos: noisy


def _setup(toy_path):
    config = tiny_config("bc-rnn", toy_path)
    ds = load_dataset(config.data, next_obs=False)
    learner = make_learner(config.algo)
    state = jax.jit(learner.init)(jax.random.PRNGKey(3), spec_of(ds))
    return config, ds, learner, state


def test_act_step_by_step_equals_the_training_forward_pass(toy_path):
    config, ds, learner, state = _setup(toy_path)
    batch = learner.sample(jax.random.PRNGKey(0), ds.data, ds.data.train_idx)  # (B, 10, ·) raw data
    params = learner.policy(state)

    def rollout(carry, obs_t):
        action, carry = learner.act(params, obs_t, batch.goal, carry, None)
        return carry, action

    carry = learner.initial_carry((config.algo.batch_size,))
    _, actions = jax.jit(lambda c: jax.lax.scan(rollout, c, jnp.swapaxes(batch.obs, 0, 1)))(carry)
    acted_loss = jnp.mean((jnp.swapaxes(actions, 0, 1) - batch.actions) ** 2)
    np.testing.assert_allclose(acted_loss, learner.evaluate(state, batch, None)["loss"], rtol=1e-5)


def test_act_resets_the_lstm_every_sequence_length(toy_path):
    config, ds, learner, state = _setup(toy_path)
    params = learner.policy(state)
    obs, goal = ds.data.obs[:4], ds.data.goal[:4]
    act = jax.jit(learner.act)
    fresh, _ = act(params, obs, goal, learner.initial_carry((4,)), None)
    carry = learner.initial_carry((4,))
    for _ in range(config.algo.seq_len - 1):
        _, carry = act(params, obs, goal, carry, None)
    before_reset, carry = act(params, obs, goal, carry, None)
    after_reset, _ = act(params, obs, goal, carry, None)
    assert int(carry.step[0]) == config.algo.seq_len
    assert not np.allclose(before_reset, fresh, atol=1e-6)  # memory of 9 steps changes the action
    np.testing.assert_allclose(after_reset, fresh, atol=1e-6)
    assert np.all(np.abs(np.asarray(fresh)) <= 1.0)
