"""`act` runs inside jit, vmap over seeds and lax.scan over time, as the MJX evaluator calls it."""

from __future__ import annotations

import jax
import numpy as np
import pytest

from learners import load_dataset, seed_keys
from learners.train import programs, spec_of

from tests.learners.tiny import tiny_config

STEPS, ENVS = 12, 3  # more steps than BC-RNN's sequence length, so its carry resets once


@pytest.mark.parametrize("algo", ["bc-rnn", "bcq"])
def test_act_under_jit_vmap_scan(toy_path, algo):
    config = tiny_config(algo, toy_path, seeds=2)
    ds = load_dataset(config.data, config.algo.needs_next_obs)
    progs = programs(config, ds.action_dim)
    learner = progs.learner
    params = jax.vmap(learner.policy)(progs.init_runners(seed_keys(config), spec_of(ds)).state)
    obs0, goal = ds.data.obs[:ENVS], ds.data.goal[:ENVS]

    def rollout(params, key):
        def step(c, k):
            obs, carry = c
            action, carry = learner.act(params, obs, goal, carry, k)
            obs = obs.at[..., 7:10].add(0.005 * action[..., :3])  # the object follows the command
            return (obs, carry), action

        init = (obs0, learner.initial_carry((ENVS,)))
        return jax.lax.scan(step, init, jax.random.split(key, STEPS))[1]

    keys = jax.random.split(jax.random.PRNGKey(0), config.seeds)
    actions = np.asarray(jax.jit(jax.vmap(rollout))(params, keys))
    assert actions.shape == (config.seeds, STEPS, ENVS, 7)
    assert np.isfinite(actions).all() and np.abs(actions).max() <= 1.0
    assert not np.allclose(actions[0], actions[1])  # seeds differ
    single = jax.jit(rollout)
    for seed in range(config.seeds):
        alone = single(jax.tree.map(lambda x: x[seed], params), keys[seed])
        np.testing.assert_allclose(actions[seed], alone, rtol=1e-5, atol=1e-6)
