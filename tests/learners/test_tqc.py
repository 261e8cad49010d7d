"""TQC: truncated targets, the quantile loss, one update, velocity features, acting, checkpoints."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from learners.checkpoint import Checkpoints
from learners.sampling import Batch
from learners.tqc import FEATURE_DIM, GOAL_DIM, TQCConfig, make, quantile_huber_loss, truncated_target
from learners.tqc_checkpoint import is_tqc_run, load_tqc_checkpoint, tqc_meta
from learners.velocity import push_velocity

TINY = TQCConfig(hidden=(32, 32), batch_size=64)


def test_truncation_drops_the_top_quantiles_of_the_pooled_critics():
    low = jnp.arange(25.0)
    high = 100.0 + jnp.arange(25.0)
    quantiles = jnp.stack([high, low])[:, None, None, :] * jnp.ones((2, 3, 4, 25))  # (C, *B, Q)
    kept = truncated_target(quantiles, TQCConfig().kept_quantiles)
    assert kept.shape == (3, 4, 46)
    # The 4 largest of the 50 pooled atoms are dropped, here all from the second critic.
    np.testing.assert_array_equal(kept[1, 2], np.concatenate([np.arange(25.0), 100.0 + np.arange(21.0)]))


def _naive_loss(current, target):
    c, b, q = current.shape
    total = 0.0
    for i in range(c):
        for j in range(b):
            for k in range(q):
                tau = (k + 0.5) / q
                for t in target[j]:
                    d = t - current[i, j, k]
                    huber = 0.5 * d * d if abs(d) <= 1 else abs(d) - 0.5
                    total += abs(tau - (d < 0)) * huber
    return total / (c * b * q * target.shape[1])


def test_quantile_huber_loss_matches_its_definition():
    rng = np.random.default_rng(0)
    current, target = rng.normal(0, 2, (2, 3, 5)), rng.normal(0, 2, (3, 7))
    assert quantile_huber_loss(jnp.asarray(current), jnp.asarray(target)).shape == ()
    np.testing.assert_allclose(quantile_huber_loss(jnp.asarray(current), jnp.asarray(target)),
                               _naive_loss(current, target), rtol=1e-5)


def test_minimising_the_quantile_loss_finds_the_target_quantiles():
    # With a spread much wider than the Huber threshold (1), the minimiser is close to the quantiles.
    target = jax.random.exponential(jax.random.PRNGKey(0), (1, 4000)) * 50.0
    q = jnp.zeros((1, 1, 25))
    grad = jax.jit(jax.grad(quantile_huber_loss))
    for _ in range(3000):
        q = q - 50.0 * grad(q, target)
    expected = np.quantile(np.asarray(target[0]), (np.arange(25) + 0.5) / 25)
    np.testing.assert_allclose(np.asarray(q[0, 0]), expected, rtol=0.05, atol=0.6)


def _batch(key, n=64):
    k = jax.random.split(key, 5)
    return Batch(obs=jax.random.normal(k[0], (n, FEATURE_DIM)), goal=jax.random.normal(k[1], (n, GOAL_DIM)),
                 actions=jax.random.uniform(k[2], (n, 7), minval=-1, maxval=1),
                 rewards=-(jax.random.uniform(k[3], (n,)) < 0.5).astype(jnp.float32), dones=jnp.zeros(n),
                 next_obs=jax.random.normal(k[4], (n, FEATURE_DIM)))


def test_update_steps_all_losses_and_polyak_averages_the_targets():
    tqc = make(TINY)
    state = jax.jit(tqc.init)(jax.random.PRNGKey(0))
    new, metrics = jax.jit(tqc.update)(state, _batch(jax.random.PRNGKey(1)))
    assert set(metrics) == {"critic_loss", "actor_loss", "ent_coef", "ent_coef_loss", "entropy", "q_mean"}
    assert all(np.isfinite(float(v)) for v in metrics.values())
    assert float(metrics["ent_coef"]) == pytest.approx(1.0)  # the coefficient before its first step
    assert float(new.log_ent_coef) < 0.0  # the entropy is above the target −7 at first: α shrinks
    for name in ("actor", "critic"):
        assert not np.allclose(jax.tree.leaves(getattr(new, name))[0], jax.tree.leaves(getattr(state, name))[0])
    expected = jax.tree.map(lambda c, t: TINY.tau * c + (1 - TINY.tau) * t, new.critic, state.critic_target)
    jax.tree.map(lambda a, b: np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-7), new.critic_target, expected)
    assert int(new.step) == 1


def test_observe_adds_the_velocity_since_the_previous_observation():
    tqc = make(TINY)
    obs0 = jnp.asarray([0.5, 0.1, 0.7, 1, 0, 0, 0, 0.6, 0.0, 0.68, 1, 0, 0, 0], jnp.float32)
    yaw = 0.02  # the object turns about z by 0.02 rad in one 0.05 s step
    obs1 = obs0.at[:3].add(jnp.asarray([0.01, 0.0, -0.005])).at[7:10].add(jnp.asarray([0.0, 0.02, 0.0]))
    obs1 = obs1.at[10:14].set(jnp.asarray([np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]))
    x0, carry = tqc.observe(obs0, tqc.initial_carry(()))
    x1, _ = tqc.observe(obs1, carry)
    assert x0.shape == (FEATURE_DIM,) and np.all(np.asarray(x0[14:]) == 0.0)
    np.testing.assert_allclose(x1[:14], obs1)
    np.testing.assert_allclose(x1[14:], [0.2, 0, -0.1, 0, 0.4, 0, 0, 0, 0.4], atol=1e-4)
    flipped = obs1.at[10:14].multiply(-1.0)  # the same rotation: the same angular velocity
    np.testing.assert_allclose(push_velocity(obs0, flipped, 0.05), push_velocity(obs0, obs1, 0.05), atol=1e-6)


STEPS, ENVS, SEEDS = 6, 3, 2


def test_act_under_jit_vmap_scan():
    tqc = make(TINY)
    states = jax.vmap(tqc.init)(jax.random.split(jax.random.PRNGKey(0), SEEDS))
    params = jax.vmap(tqc.policy)(states)
    obs0 = jax.random.normal(jax.random.PRNGKey(1), (ENVS, 14)) * 0.1
    goal = jnp.zeros((ENVS, 3))

    def rollout(params, key):
        def step(c, k):
            obs, carry = c
            action, carry = tqc.act(params, obs, goal, carry, k)
            return (obs.at[..., 7:10].add(0.01 * action[..., :3]), carry), action

        return jax.lax.scan(step, (obs0, tqc.initial_carry((ENVS,))), jax.random.split(key, STEPS))[1]

    keys = jax.random.split(jax.random.PRNGKey(2), SEEDS)
    actions = np.asarray(jax.jit(jax.vmap(rollout))(params, keys))
    assert actions.shape == (SEEDS, STEPS, ENVS, 7)
    assert np.isfinite(actions).all() and np.abs(actions).max() <= 1.0
    assert not np.allclose(actions[0], actions[1])
    for seed in range(SEEDS):
        alone = jax.jit(rollout)(jax.tree.map(lambda x: x[seed], params), keys[seed])
        np.testing.assert_allclose(actions[seed], alone, rtol=1e-5, atol=1e-6)
    # Deterministic: the key does not matter; exploration samples around tanh(mean).
    p0 = jax.tree.map(lambda x: x[0], params)
    carry = tqc.initial_carry((ENVS,))
    a1, _ = tqc.act(p0, obs0, goal, carry, jax.random.PRNGKey(5))
    a2, _ = tqc.act(p0, obs0, goal, carry, jax.random.PRNGKey(6))
    np.testing.assert_array_equal(a1, a2)
    features, _ = tqc.observe(obs0, carry)
    sampled = tqc.explore(p0, features, goal, jax.random.PRNGKey(7))
    assert sampled.shape == (ENVS, 7) and not np.allclose(sampled, a1)


def test_config_rejects_dropping_every_quantile():
    with pytest.raises(ValueError, match="drop_per_net"):
        TQCConfig(drop_per_net=25)


def test_checkpoint_round_trip(tmp_path):
    tqc = make(TINY)
    states = jax.vmap(tqc.init)(jax.random.split(jax.random.PRNGKey(0), SEEDS))
    batches = jax.vmap(_batch)(jax.random.split(jax.random.PRNGKey(1), SEEDS))
    states, _ = jax.jit(jax.vmap(tqc.update))(states, batches)
    ckpts = Checkpoints(tmp_path / "run" / "checkpoints")
    for episodes in (500, 1000):
        ckpts.save(episodes, states, tqc_meta(TINY, episodes, SEEDS, 7))
    ckpts.close()
    restored = load_tqc_checkpoint(tmp_path / "run")
    assert restored.epoch == 1000 and restored.config.algo == TINY and restored.config.seeds == SEEDS and restored.learner.name == "tqc"
    jax.tree.map(np.testing.assert_array_equal, restored.state, states)
    params = restored.policy_params()
    assert jax.tree.leaves(params)[0].shape[0] == SEEDS
    assert load_tqc_checkpoint(tmp_path / "run", episodes=500).epoch == 500
    assert is_tqc_run(tmp_path / "run")
    with pytest.raises(ValueError, match="no checkpoint after 700 episodes"):
        load_tqc_checkpoint(tmp_path / "run", episodes=700)
