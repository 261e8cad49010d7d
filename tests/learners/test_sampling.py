"""Minibatch sampling: robomimic's edge padding for windows, aligned (s, a, r, s', done, goal)."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from learners.dataset import Data
from learners.sampling import sample_transitions, sample_windows

LENGTHS = (3, 5, 1)  # three demos; rows 0-2, 3-7, 8


def _data() -> Data:
    n = sum(LENGTHS)
    demo = np.repeat(np.arange(len(LENGTHS)), LENGTHS)
    ends = np.cumsum(LENGTHS) - 1
    row = np.arange(n, dtype=np.float32)
    return Data(obs=jnp.stack([row, row], 1), goal=jnp.asarray(demo[:, None] * 10.0, jnp.float32),
                actions=jnp.stack([-row] * 7, 1), rewards=jnp.asarray(row / 10), dones=jnp.asarray(
                    np.isin(np.arange(n), ends), jnp.float32), next_obs=jnp.stack([row + 1, row + 1], 1),
                last=jnp.asarray(ends[demo], jnp.int32), train_idx=jnp.arange(n, dtype=jnp.int32),
                valid_idx=jnp.arange(3, 8, dtype=jnp.int32))


def test_windows_repeat_the_last_frame_past_a_demo_end():
    data = _data()
    batch = jax.jit(sample_windows, static_argnums=(3, 4))(jax.random.PRNGKey(0), data, data.train_idx, 500, 4)
    assert batch.obs.shape == (500, 4, 2) and batch.actions.shape == (500, 4, 7) and batch.goal.shape == (500, 1)
    rows = np.asarray(batch.obs[..., 0]).astype(int)
    last = np.asarray(data.last)
    starts = rows[:, 0]
    expected = np.minimum(starts[:, None] + np.arange(4), last[starts][:, None])
    np.testing.assert_array_equal(rows, expected)
    np.testing.assert_array_equal(np.asarray(batch.actions[..., 0]), -expected)
    np.testing.assert_array_equal(np.asarray(batch.goal[:, 0]), np.asarray(data.goal[starts, 0]))
    assert set(starts) == set(range(9))  # every row can start a window


def test_windows_and_transitions_stay_in_the_requested_split():
    data = _data()
    key = jax.random.PRNGKey(1)
    windows = sample_windows(key, data, data.valid_idx, 200, 3)
    assert set(np.asarray(windows.obs[:, 0, 0]).astype(int)) == set(range(3, 8))
    t = sample_transitions(key, data, data.valid_idx, 200)
    rows = np.asarray(t.obs[:, 0]).astype(int)
    assert set(rows) == set(range(3, 8))
    np.testing.assert_array_equal(np.asarray(t.next_obs[:, 0]), rows + 1)
    np.testing.assert_array_equal(np.asarray(t.actions[:, 3]), -rows)
    np.testing.assert_allclose(np.asarray(t.rewards), rows / 10, rtol=1e-6)
    np.testing.assert_array_equal(np.asarray(t.dones), (rows == 7).astype(np.float32))
