"""Minibatches drawn inside jit from the shared device arrays (uniform, with replacement)."""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

from learners.dataset import Data


@struct.dataclass
class Batch:
    """A minibatch of raw (unnormalised) data; window batches carry a time axis after the batch axis."""

    obs: jnp.ndarray                      # (B, [T,] Do)
    goal: jnp.ndarray                     # (B, Dg): constant within a demo
    actions: jnp.ndarray                  # (B, [T,] A)
    rewards: jnp.ndarray | None = None    # (B,)
    dones: jnp.ndarray | None = None      # (B,)
    next_obs: jnp.ndarray | None = None   # (B, Do)


def sample_windows(key, data: Data, rows: jnp.ndarray, batch_size: int, seq_len: int) -> Batch:
    """Windows of `seq_len` steps starting at uniformly drawn rows of `rows`.

    Steps past the end of a demo repeat its last frame (robomimic's pad_seq_length).
    """
    start = rows[jax.random.randint(key, (batch_size,), 0, rows.shape[0])]
    steps = jnp.minimum(start[:, None] + jnp.arange(seq_len), data.last[start][:, None])
    return Batch(obs=data.obs[steps], goal=data.goal[start], actions=data.actions[steps])


def sample_transitions(key, data: Data, rows: jnp.ndarray, batch_size: int) -> Batch:
    """(s, a, r, s', done, goal) transitions at uniformly drawn rows of `rows`."""
    i = rows[jax.random.randint(key, (batch_size,), 0, rows.shape[0])]
    return Batch(obs=data.obs[i], goal=data.goal[i], actions=data.actions[i],
                 rewards=data.rewards[i], dones=data.dones[i], next_obs=data.next_obs[i])
