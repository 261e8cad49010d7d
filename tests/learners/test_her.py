"""HER buffer: whole episodes in a ring, 'future' relabeling with the right goals, rewards and rate."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from learners import her
from learners.her import HERConfig

T, D, A = 5, 4, 2  # horizon, observation width, action width


def _episodes(ids):
    """Episodes whose observation at step t is (id, t, 0, 0) and whose goal is (id, -1)."""
    ids = jnp.asarray(ids, jnp.float32)
    t = jnp.arange(T + 1, dtype=jnp.float32)
    obs = jnp.stack([jnp.broadcast_to(ids[:, None], (len(ids), T + 1)),
                     jnp.broadcast_to(t, (len(ids), T + 1)),
                     jnp.zeros((len(ids), T + 1)), jnp.zeros((len(ids), T + 1))], axis=-1)
    actions = jnp.broadcast_to(jnp.stack([ids[:, None] + 0 * t[:T], t[:T] + 0 * ids[:, None]], -1), (len(ids), T, A))
    return obs, actions, jnp.stack([ids, -jnp.ones_like(ids)], axis=-1)


achieved = lambda obs: obs[..., :2]
reward = lambda next_obs, goal: -jnp.abs(achieved(next_obs) - goal).sum(-1)


def test_ring_keeps_whole_blocks_and_overwrites_the_oldest():
    assert her.capacity_episodes(HERConfig(buffer_size=1000), horizon=T, block=3) == 198
    with pytest.raises(ValueError, match="fewer than"):
        her.capacity_episodes(HERConfig(buffer_size=10), horizon=T, block=3)
    buffer = her.init_buffer(4, T, D, A, 2)
    for block in ([0, 1], [2, 3], [4, 5]):
        buffer = her.add(buffer, *_episodes(block))
    assert int(buffer.ptr) == 2 and int(buffer.stored) == 4
    np.testing.assert_array_equal(buffer.goal[:, 0], [4, 5, 2, 3])
    with pytest.raises(ValueError, match="whole blocks"):
        her.add(buffer, *_episodes([6, 7, 8]))


def test_future_relabeling():
    buffer = her.init_buffer(6, T, D, A, 2)
    buffer = her.add(buffer, *_episodes([10, 11]))  # 2 of 6 slots hold episodes
    sample = jax.jit(her.make_sampler(HERConfig(n_sampled_goal=4), 20000, achieved, reward))
    batch = jax.tree.map(np.asarray, sample(jax.random.PRNGKey(0), buffer))
    episode, t = batch.obs[:, 0], batch.obs[:, 1]
    assert set(np.unique(episode)) == {10.0, 11.0}  # only stored episodes
    assert set(np.unique(t)) == set(range(T))
    np.testing.assert_array_equal(batch.next_obs[:, 0], episode)  # next observation of the same episode
    np.testing.assert_array_equal(batch.next_obs[:, 1], t + 1)
    np.testing.assert_array_equal(batch.actions, np.stack([episode, t], -1))
    relabeled = batch.goal[:, 1] >= 0
    assert abs(relabeled.mean() - 0.8) < 0.015
    np.testing.assert_array_equal(batch.goal[:, 0], episode)  # every goal comes from the transition's episode
    future = batch.goal[relabeled, 1]
    assert (future >= t[relabeled] + 1).all() and (future <= T).all()
    first = t[relabeled] == 0  # from t = 0 the future step is uniform over 1..T
    counts = np.bincount(future[first].astype(int), minlength=T + 1)[1:]
    assert counts.min() > 0.8 * counts.mean()
    np.testing.assert_allclose(batch.rewards, -np.abs(batch.next_obs[:, :2] - batch.goal).sum(-1))
    assert (batch.rewards[relabeled][future == t[relabeled] + 1] == 0).all()  # the next step achieves it
    assert (batch.dones == 0).all()
