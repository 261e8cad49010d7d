"""Goal-conditioned BC-RNN with robomimic's settings for machine-generated data.

LSTM 2 × 400 over windows of 10 steps, no GMM and no MLP after the RNN: a linear layer to the action
and tanh. The goal is concatenated to the observation at every step. L2 loss, Adam 1e-4, batch 100.
When acting, the LSTM state is reset every `seq_len` steps, as robomimic's rollouts do.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import flax.linen as nn
import jax
import jax.numpy as jnp
import optax
from flax import struct

from learners import schema
from learners.learner import Learner, Spec
from learners.nets import LSTM, Dense
from learners.normalize import NormStats
from learners.sampling import sample_windows


@dataclasses.dataclass(frozen=True)
class BCRNNConfig:
    """Hyperparameters (robomimic `generate_paper_configs.py`, BC-RNN on low-dim MG data)."""

    name: ClassVar[str] = "bc-rnn"
    needs_next_obs: ClassVar[bool] = False

    hidden_dim: int = 400
    num_layers: int = 2
    seq_len: int = 10
    learning_rate: float = 1e-4
    batch_size: int = 100
    unroll: bool = True  # the LSTM's time loop in Python, batch-major (False: lax.scan, for long windows)


@struct.dataclass
class BCRNNState:
    params: dict
    opt_state: optax.OptState
    norm: NormStats
    step: jnp.ndarray


@struct.dataclass
class RNNCarry:
    """Rollout memory: steps taken since the episode start, and the LSTM state (layers, *B, H)."""

    step: jnp.ndarray
    h: jnp.ndarray
    c: jnp.ndarray


class _Policy(nn.Module):
    hidden_dim: int
    num_layers: int
    action_dim: int
    unroll: bool

    @nn.compact
    def __call__(self, x, carry):
        ys, carry = LSTM(self.hidden_dim, self.num_layers, self.unroll)(x, carry)
        return jnp.tanh(Dense(self.action_dim)(ys)), carry


def make(config: BCRNNConfig, action_dim: int = schema.ACTION_DIM) -> Learner:
    net = _Policy(config.hidden_dim, config.num_layers, action_dim, config.unroll)
    opt = optax.adam(config.learning_rate)

    def zeros(batch_shape):
        shape = (config.num_layers, *batch_shape, config.hidden_dim)
        return jnp.zeros(shape), jnp.zeros(shape)

    def inputs(norm, obs, goal):
        """obs (*B, T, Do), goal (*B, Dg) → normalised (*B, T, Do + Dg)."""
        g = jnp.broadcast_to(norm.goal(goal)[..., None, :], obs.shape[:-1] + goal.shape[-1:])
        return jnp.concatenate([norm.obs(obs), g], axis=-1)

    def loss_fn(params, norm, batch):
        x = inputs(norm, batch.obs, batch.goal)
        pred, _ = net.apply(params, x, zeros(x.shape[:-2]))
        return jnp.mean((pred - batch.actions) ** 2)

    def init(key, spec: Spec) -> BCRNNState:
        x = jnp.zeros((1, config.seq_len, spec.obs_dim + spec.goal_dim))
        params = net.init(key, x, zeros((1,)))
        return BCRNNState(params, opt.init(params), spec.norm, jnp.zeros((), jnp.int32))

    def update(state: BCRNNState, batch):
        loss, grads = jax.value_and_grad(loss_fn)(state.params, state.norm, batch)
        updates, opt_state = opt.update(grads, state.opt_state, state.params)
        params = optax.apply_updates(state.params, updates)
        return state.replace(params=params, opt_state=opt_state, step=state.step + 1), {"loss": loss}

    def evaluate(state: BCRNNState, batch, key):
        return {"loss": loss_fn(state.params, state.norm, batch)}

    def sample(key, data, rows):
        return sample_windows(key, data, rows, config.batch_size, config.seq_len)

    def policy(state: BCRNNState):
        return {"net": state.params, "norm": state.norm}

    def initial_carry(batch_shape=()) -> RNNCarry:
        return RNNCarry(jnp.zeros(batch_shape, jnp.int32), *zeros(batch_shape))

    def act(params, obs, goal, carry: RNNCarry, key=None):
        fresh = (carry.step % config.seq_len == 0)[None, ..., None]
        state = (jnp.where(fresh, 0.0, carry.h), jnp.where(fresh, 0.0, carry.c))
        action, (h, c) = net.apply(params["net"], inputs(params["norm"], obs[..., None, :], goal), state)
        return action[..., 0, :], RNNCarry(carry.step + 1, h, c)

    return Learner(config.name, init, update, evaluate, sample, policy, act, initial_carry)
