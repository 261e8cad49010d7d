"""Hindsight experience replay on the device: a ring of whole episodes and 'future' goal relabeling.

Episodes all last `horizon` steps and are added in blocks (one per parallel environment), so a
slot holds observations (T + 1, D), actions (T, A) and the goal (G). Sampling draws transitions
uniformly; with probability k / (k + 1) (k = `n_sampled_goal`, 0.8 for RL Zoo's k = 4) a transition's
goal is replaced by the goal achieved at a uniformly drawn later step of its episode (t' in t+1..T,
sb3's 'future' strategy), and the reward is recomputed for the goal it ends up with. Episodes end by
time limit only, so `dones` are 0 (bootstrap always, as sb3 does for timeouts).
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import jax
import jax.numpy as jnp
from flax import struct

from learners.errors import LearnerError
from learners.sampling import Batch


@dataclasses.dataclass(frozen=True)
class HERConfig:
    buffer_size: int = 1_000_000   # transitions (RL Zoo); the ring holds buffer_size // horizon episodes
    n_sampled_goal: int = 4        # 'future' goals per real one

    @property
    def relabel_prob(self) -> float:
        return self.n_sampled_goal / (self.n_sampled_goal + 1)


@struct.dataclass
class EpisodeBuffer:
    obs: jnp.ndarray       # (E, T + 1, D) observation features
    actions: jnp.ndarray   # (E, T, A)
    goal: jnp.ndarray      # (E, G)
    ptr: jnp.ndarray       # () slot of the next block
    stored: jnp.ndarray    # () slots holding an episode (0..E)

    @property
    def capacity(self) -> int:
        return self.obs.shape[0]

    @property
    def horizon(self) -> int:
        return self.actions.shape[1]


def capacity_episodes(config: HERConfig, horizon: int, block: int) -> int:
    """Ring size [episodes]: buffer_size // horizon rounded down to whole blocks of `block` episodes."""
    episodes = (config.buffer_size // horizon) // block * block
    if episodes < block:
        raise LearnerError(f"buffer_size {config.buffer_size} holds fewer than {block} episodes of "
                           f"{horizon} steps; raise it to at least {block * horizon}")
    return episodes


def init_buffer(capacity: int, horizon: int, obs_dim: int, action_dim: int, goal_dim: int) -> EpisodeBuffer:
    return EpisodeBuffer(jnp.zeros((capacity, horizon + 1, obs_dim)), jnp.zeros((capacity, horizon, action_dim)),
                         jnp.zeros((capacity, goal_dim)), jnp.zeros((), jnp.int32), jnp.zeros((), jnp.int32))


def add(buffer: EpisodeBuffer, obs, actions, goal) -> EpisodeBuffer:
    """Store a block of N whole episodes: obs (N, T + 1, D), actions (N, T, A), goal (N, G).

    The ring size must be a multiple of N (see `capacity_episodes`); the oldest block is overwritten.
    """
    n = goal.shape[0]
    if buffer.capacity % n:
        raise LearnerError(f"buffer of {buffer.capacity} episodes does not hold whole blocks of {n}")
    put = lambda store, block: jax.lax.dynamic_update_slice_in_dim(store, block, buffer.ptr, axis=0)
    return EpisodeBuffer(put(buffer.obs, obs), put(buffer.actions, actions), put(buffer.goal, goal),
                         (buffer.ptr + n) % buffer.capacity, jnp.minimum(buffer.stored + n, buffer.capacity))


def make_sampler(config: HERConfig, batch_size: int, achieved: Callable, reward: Callable):
    """sample(key, buffer) -> Batch of `batch_size` relabeled transitions (the buffer must hold one).

    achieved(obs) -> goal the observation reaches; reward(next_obs, goal) -> reward of a transition.
    """
    def sample(key, buffer: EpisodeBuffer) -> Batch:
        k_ep, k_t, k_relabel, k_future = jax.random.split(key, 4)
        horizon = buffer.horizon
        episode = jax.random.randint(k_ep, (batch_size,), 0, buffer.stored)
        t = jax.random.randint(k_t, (batch_size,), 0, horizon)
        future = t + 1 + jnp.floor(jax.random.uniform(k_future, (batch_size,)) * (horizon - t)).astype(jnp.int32)
        future = jnp.minimum(future, horizon)
        relabel = jax.random.uniform(k_relabel, (batch_size,)) < config.relabel_prob
        goal = jnp.where(relabel[:, None], achieved(buffer.obs[episode, future]), buffer.goal[episode])
        next_obs = buffer.obs[episode, t + 1]
        return Batch(obs=buffer.obs[episode, t], goal=goal, actions=buffer.actions[episode, t],
                     rewards=reward(next_obs, goal), dones=jnp.zeros((batch_size,)), next_obs=next_obs)

    return sample
