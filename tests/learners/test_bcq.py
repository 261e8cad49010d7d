"""BCQ on the toy: Q-values stay finite and bounded, actions stay in the data's support."""

from __future__ import annotations

import jax
import numpy as np

from learners import load_dataset, make_learner, with_overrides
from learners.synthetic import GRIPPER

from tests.learners.tiny import tiny_config, train_epochs


def test_q_values_finite_and_actions_in_data_support(toy_path):
    config = tiny_config("bcq", toy_path, seeds=2)
    ds = load_dataset(config.data)
    runners, metrics = train_epochs(config, ds, epochs=25)  # 500 gradient steps
    q_bound = 1.0 / (1.0 - config.algo.discount)  # rewards lie in [0, 1]
    for name in ("train/q_mean", "train/q_target_mean", "valid/q_mean", "valid/q_target_mean"):
        q = np.asarray(metrics[name])
        assert np.isfinite(q).all() and (q > -0.5).all() and (q < q_bound).all(), name
    assert np.isfinite(np.asarray(metrics["train/critic1_loss"])).all()

    learner = make_learner(config.algo)
    rows = ds.data.valid_idx
    obs, goal, data_actions = ds.data.obs[rows], ds.data.goal[rows], np.asarray(ds.data.actions)
    act = jax.jit(learner.act)
    for seed in range(config.seeds):
        params = learner.policy(jax.tree.map(lambda x: x[seed], runners.state))
        actions, _ = act(params, obs, goal, learner.initial_carry(), jax.random.PRNGKey(0))
        actions = np.asarray(actions)
        assert actions.shape == (len(rows), 7) and np.isfinite(actions).all()
        # Proposals come from the VAE of the data's actions, perturbed by at most 0.05; an untrained
        # policy misses these bounds (gripper deviation ~0.37, mean action error ~0.35).
        margin = config.algo.perturbation_scale + 0.15
        assert (actions >= data_actions.min(0) - margin).all()
        assert (actions <= data_actions.max(0) + margin).all()
        assert np.abs(actions[:, 6] - GRIPPER).max() < 0.2  # the data's constant gripper command
        # The data is deterministic, so its support at a state is that state's action.
        assert np.abs(actions - data_actions[np.asarray(rows)]).mean() < 0.1


def test_value_bounds_hold_the_critics_inside_them(toy_path):
    # toy rewards lie in [0, 1]; unbounded, this critic's estimates are 0.18-0.33 over these 5 epochs
    # (the returns reach 1 / (1 - discount)), so only the squashing keeps Q inside [1, 1.5]
    config = with_overrides(tiny_config("bcq", toy_path, seeds=1), {"algo.value_bounds": "[1.0, 1.5]"})
    _, metrics = train_epochs(config, load_dataset(config.data), epochs=5)
    for name in ("train/q_mean", "valid/q_mean"):
        q = np.asarray(metrics[name])
        assert ((q > 1.0) & (q < 1.5)).all(), (name, q)
