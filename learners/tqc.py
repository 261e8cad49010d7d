"""TQC (truncated quantile critics) for the goal-conditioned push, as pure, vmappable functions.

Settings of RL Zoo's TQC on FetchPush (facts.md §D; unset ones from sb3-contrib's defaults):
2 critics × 25 quantiles; the target keeps the 46 smallest of the 50 next-state quantiles (top 2 per
critic dropped); entropy coefficient learned from 1.0 towards target entropy −action_dim; ReLU MLPs
[512, 512, 512] for actor and critics; Adam 1e-3 for all three losses; τ 0.05; γ 0.95; batch 2048.
One `update` follows sb3-contrib's order: entropy-coefficient step, critic step, actor step against
the updated critics (with the coefficient from before its step), Polyak update of the target critics.

Policy input: the 14-D observation, its velocity since the previous observation (the carry holds
that observation, see learners/velocity.py) and the 3-D goal, all raw (RL Zoo does not normalise
FetchPush; positions are in m, velocities in m/s and rad/s). The actor is a tanh-squashed Gaussian
(log std clipped to [-20, 2]); `act` returns the deterministic action tanh(mean).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, ClassVar

import jax
import jax.numpy as jnp
import optax
from flax import struct

from learners import schema
from learners.errors import LearnerError
from learners.nets import MLP
from learners.sampling import Batch
from learners.velocity import OBS_DIM, VELOCITY_DIM, push_velocity

GOAL_DIM = sum(schema.KEY_DIMS[k] for k in schema.GOAL_KEYS)
LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0


@dataclasses.dataclass(frozen=True)
class TQCConfig:
    name: ClassVar[str] = "tqc"

    hidden: tuple[int, ...] = (512, 512, 512)
    n_critics: int = 2
    n_quantiles: int = 25
    drop_per_net: int = 2           # top quantiles dropped from the target, per critic
    learning_rate: float = 1e-3     # actor, critics and entropy coefficient
    gamma: float = 0.95
    tau: float = 0.05               # Polyak step of the target critics
    batch_size: int = 2048
    init_ent_coef: float = 1.0
    ctrl_dt_s: float = 0.05         # time between observations [s] (velocity features)

    def __post_init__(self):
        if not 0 <= self.drop_per_net < self.n_quantiles:
            raise LearnerError(f"drop_per_net must lie in [0, n_quantiles={self.n_quantiles}), "
                               f"got {self.drop_per_net}")
        if self.n_critics < 1 or self.batch_size < 1 or self.init_ent_coef <= 0:
            raise LearnerError("n_critics and batch_size must be at least 1 and init_ent_coef positive")

    @property
    def kept_quantiles(self) -> int:
        return self.n_critics * (self.n_quantiles - self.drop_per_net)


@struct.dataclass
class TQCState:
    actor: dict
    critic: dict              # ensemble, leading axis n_critics
    critic_target: dict
    log_ent_coef: jnp.ndarray  # ()
    actor_opt: optax.OptState
    critic_opt: optax.OptState
    ent_opt: optax.OptState
    key: jnp.ndarray          # action noise of the updates
    step: jnp.ndarray


@struct.dataclass
class TQCCarry:
    """Rollout memory: the previous observation, and whether there was one (the first step has none)."""

    prev_obs: jnp.ndarray     # (*B, 14)
    started: jnp.ndarray      # (*B,) bool


@dataclasses.dataclass(frozen=True)
class TQC:
    """TQC's pure functions with the configuration closed over.

    The acting half (`name`, `policy`, `act`, `initial_carry`) is the `learners.Learner` interface,
    so the evaluators run TQC checkpoints like the offline learners'. Minibatches come from the HER
    buffer (learners/her.py) with `obs`/`next_obs` holding `observe` features.

    - init(key) -> TQCState
    - update(state, batch) -> (state, metrics)           one gradient step of all three losses
    - policy(state) -> params                             the actor
    - act(params, obs, goal, carry, key) -> (action, carry)   deterministic; obs (*B, 14), goal (*B, 3)
    - initial_carry(batch_shape) -> TQCCarry
    - observe(obs, carry) -> (features, carry)            features (*B, 23): obs and velocity
    - explore(params, features, goal, key) -> action      sampled from the squashed Gaussian
    """

    name: str
    init: Callable[..., Any]
    update: Callable[..., Any]
    policy: Callable[..., Any]
    act: Callable[..., Any]
    initial_carry: Callable[..., Any]
    observe: Callable[..., Any]
    explore: Callable[..., Any]


FEATURE_DIM = OBS_DIM + VELOCITY_DIM


def truncated_target(next_quantiles, kept: int):
    """The `kept` smallest of all critics' quantiles: (C, *B, Q) → (*B, kept), sorted."""
    pooled = jnp.moveaxis(next_quantiles, 0, -2)
    pooled = pooled.reshape(pooled.shape[:-2] + (-1,))
    return jnp.sort(pooled, axis=-1)[..., :kept]


def quantile_huber_loss(quantiles, target):
    """Quantile Huber loss (κ = 1) of quantiles (C, *B, Q) against target atoms (*B, K).

    Quantile i estimates the fraction (i + 0.5) / Q; the mean runs over critics, batch, quantiles and
    target atoms (sb3-contrib's `sum_over_quantiles=False`).
    """
    n = quantiles.shape[-1]
    delta = target[None, ..., None, :] - quantiles[..., :, None]  # (C, *B, Q, K)
    huber = jnp.where(jnp.abs(delta) <= 1.0, 0.5 * delta**2, jnp.abs(delta) - 0.5)
    tau = (jnp.arange(n) + 0.5) / n
    weight = jnp.abs(tau[:, None] - jax.lax.stop_gradient((delta < 0).astype(delta.dtype)))
    return jnp.mean(weight * huber)


def make(config: TQCConfig, action_dim: int = schema.ACTION_DIM) -> TQC:
    actor = MLP(config.hidden, 2 * action_dim)
    critic = MLP(config.hidden, config.n_quantiles)
    actor_opt = optax.adam(config.learning_rate)
    critic_opt = optax.adam(config.learning_rate)
    ent_opt = optax.adam(config.learning_rate)
    target_entropy = -float(action_dim)
    cat = lambda *xs: jnp.concatenate(xs, axis=-1)

    def gaussian(actor_params, inputs):
        mean, log_std = jnp.split(actor.apply(actor_params, inputs), 2, axis=-1)
        return mean, jnp.clip(log_std, LOG_STD_MIN, LOG_STD_MAX)

    def sample(actor_params, inputs, key):
        """Squashed-Gaussian action and its log-density (tanh change of variables, stable form)."""
        mean, log_std = gaussian(actor_params, inputs)
        eps = jax.random.normal(key, mean.shape)
        u = mean + jnp.exp(log_std) * eps
        log_normal = -0.5 * eps**2 - log_std - 0.5 * math.log(2.0 * math.pi)
        log_det = 2.0 * (math.log(2.0) - u - jax.nn.softplus(-2.0 * u))  # log(1 - tanh(u)^2)
        return jnp.tanh(u), jnp.sum(log_normal - log_det, axis=-1)

    def quantiles(critic_params, inputs, actions):
        """All critics' quantiles, (C, *B, Q)."""
        apply = lambda p: critic.apply(p, cat(inputs, actions))
        return jax.vmap(apply)(critic_params)

    def init(key) -> TQCState:
        k_actor, k_critic, k_state = jax.random.split(key, 3)
        inputs, actions = jnp.zeros((1, FEATURE_DIM + GOAL_DIM)), jnp.zeros((1, action_dim))
        actor_params = actor.init(k_actor, inputs)
        critics = jax.vmap(lambda k: critic.init(k, cat(inputs, actions)))(
            jax.random.split(k_critic, config.n_critics))
        log_ent_coef = jnp.asarray(math.log(config.init_ent_coef), jnp.float32)
        return TQCState(actor_params, critics, critics, log_ent_coef, actor_opt.init(actor_params),
                        critic_opt.init(critics), ent_opt.init(log_ent_coef), k_state,
                        jnp.zeros((), jnp.int32))

    def update(state: TQCState, batch: Batch):
        key, k_pi, k_next = jax.random.split(state.key, 3)
        inputs, next_inputs = cat(batch.obs, batch.goal), cat(batch.next_obs, batch.goal)
        ent_coef = jnp.exp(state.log_ent_coef)

        _, log_prob = sample(state.actor, inputs, k_pi)
        ent_gap = jax.lax.stop_gradient(log_prob + target_entropy)
        ent_loss, grad = jax.value_and_grad(lambda c: -jnp.mean(c * ent_gap))(state.log_ent_coef)
        updates, e_opt = ent_opt.update(grad, state.ent_opt, state.log_ent_coef)
        log_ent_coef = optax.apply_updates(state.log_ent_coef, updates)

        next_actions, next_log_prob = sample(state.actor, next_inputs, k_next)
        atoms = truncated_target(quantiles(state.critic_target, next_inputs, next_actions),
                                 config.kept_quantiles)
        atoms = atoms - ent_coef * next_log_prob[..., None]
        target = batch.rewards[..., None] + (1.0 - batch.dones[..., None]) * config.gamma * atoms
        target = jax.lax.stop_gradient(target)

        def critic_loss(params):
            current = quantiles(params, inputs, batch.actions)
            return quantile_huber_loss(current, target), current

        (c_loss, current), grads = jax.value_and_grad(critic_loss, has_aux=True)(state.critic)
        updates, c_opt = critic_opt.update(grads, state.critic_opt, state.critic)
        critics = optax.apply_updates(state.critic, updates)

        def actor_loss(params):
            actions, logp = sample(params, inputs, k_pi)
            q = jnp.mean(quantiles(critics, inputs, actions), axis=(0, -1))
            return jnp.mean(ent_coef * logp - q), logp

        (a_loss, logp), grads = jax.value_and_grad(actor_loss, has_aux=True)(state.actor)
        updates, a_opt = actor_opt.update(grads, state.actor_opt, state.actor)
        actor_params = optax.apply_updates(state.actor, updates)

        state = TQCState(actor_params, critics, optax.incremental_update(critics, state.critic_target, config.tau),
                         log_ent_coef, a_opt, c_opt, e_opt, key, state.step + 1)
        metrics = {"critic_loss": c_loss, "actor_loss": a_loss, "ent_coef": ent_coef,
                   "ent_coef_loss": ent_loss, "entropy": -jnp.mean(logp), "q_mean": jnp.mean(current)}
        return state, metrics

    def policy(state: TQCState):
        return state.actor

    def initial_carry(batch_shape=()):
        return TQCCarry(jnp.zeros(tuple(batch_shape) + (OBS_DIM,)), jnp.zeros(batch_shape, bool))

    def observe(obs, carry: TQCCarry):
        velocity = push_velocity(carry.prev_obs, obs, config.ctrl_dt_s)
        velocity = jnp.where(carry.started[..., None], velocity, 0.0)
        return cat(obs, velocity), TQCCarry(obs, jnp.ones_like(carry.started))

    def act(params, obs, goal, carry, key=None):
        features, carry = observe(obs, carry)
        mean, _ = gaussian(params, cat(features, goal))
        return jnp.tanh(mean), carry

    def explore(params, features, goal, key):
        return sample(params, cat(features, goal), key)[0]

    return TQC(config.name, init, update, policy, act, initial_carry, observe, explore)
