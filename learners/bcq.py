"""Goal-conditioned BCQ with robomimic's settings for machine-generated low-dim data.

A conditional VAE models the data's actions; a perturbation actor shifts its samples by at most
`perturbation_scale`; an ensemble of critics is trained on targets that mix the ensemble's min and max
(weight 0.75 on the min) and maximise over `num_action_samples` proposals. One `update` follows
robomimic's order: VAE step, critic step (targets from the updated VAE and the target actor), actor
step against the updated first critic, then Polyak updates of the target critic and actor.
Acting picks, among `num_action_samples_act` perturbed proposals, the one the first critic rates best.
`value_bounds` (robomimic's option, off by default as in the paper) bounds every critic's output; the
late divergence of unbounded critics in some seeds of long runs is in experiments/BENCHMARKS.md.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import jax
import jax.numpy as jnp
import optax
from flax import struct

from learners import schema
from learners.errors import LearnerError
from learners.learner import Learner, Spec
from learners.nets import MLP
from learners.normalize import NormStats
from learners.sampling import sample_transitions


@dataclasses.dataclass(frozen=True)
class BCQConfig:
    """Hyperparameters (robomimic `generate_paper_configs.py`, BCQ on low-dim MG data)."""

    name: ClassVar[str] = "bcq"
    needs_next_obs: ClassVar[bool] = True

    batch_size: int = 100
    discount: float = 0.99
    target_tau: float = 5e-3
    critic_layers: tuple[int, ...] = (300, 400)
    critic_ensemble: int = 2
    ensemble_weight: float = 0.75      # weight of the ensemble minimum in the target
    critic_lr: float = 1e-3
    vae_layers: tuple[int, ...] = (300, 400)  # encoder and decoder
    latent_dim: int = 14
    kl_weight: float = 0.5
    vae_lr: float = 1e-3
    actor_layers: tuple[int, ...] = (300, 400)
    perturbation_scale: float = 0.05
    actor_lr: float = 1e-3
    num_action_samples: int = 10       # proposals per next state for the critic target
    num_action_samples_act: int = 100  # proposals per state when acting
    value_bounds: tuple[float, float] | None = None  # robomimic's critic.value_bounds: Q = tanh-squashed
                                                     # into [low, high]; None (the paper's) leaves it free

    def __post_init__(self):
        bounds = self.value_bounds
        if bounds is not None and not (len(bounds) == 2 and bounds[0] < bounds[1]):
            raise LearnerError(f"value_bounds must be [low, high] with low < high, got {list(bounds)}; "
                               "for rewards in [r_min, r_max] the returns lie in [r_min, r_max] / (1 - discount)")


@struct.dataclass
class BCQState:
    vae: dict                 # {"encoder": ..., "decoder": ...}
    critic: dict              # ensemble, leading axis of size critic_ensemble
    critic_target: dict
    actor: dict
    actor_target: dict
    vae_opt: optax.OptState
    critic_opt: optax.OptState
    actor_opt: optax.OptState
    norm: NormStats
    key: jnp.ndarray          # noise for VAE samples
    step: jnp.ndarray


def make(config: BCQConfig, action_dim: int = schema.ACTION_DIM) -> Learner:
    encoder = MLP(config.vae_layers, 2 * config.latent_dim)
    decoder = MLP(config.vae_layers, action_dim)
    critic = MLP(config.critic_layers, 1)
    actor = MLP(config.actor_layers, action_dim)
    vae_opt = optax.adam(config.vae_lr)
    critic_opt = optax.adam(config.critic_lr)
    actor_opt = optax.adam(config.actor_lr)
    cat = lambda *xs: jnp.concatenate(xs, axis=-1)

    def decode(vae, obs, goal, key):
        """Actions for latents drawn from the N(0, 1) prior, one per row of obs."""
        z = jax.random.normal(key, obs.shape[:-1] + (config.latent_dim,))
        return jnp.tanh(decoder.apply(vae["decoder"], cat(z, obs, goal)))

    def perturb(actor_params, obs, goal, actions):
        delta = config.perturbation_scale * jnp.tanh(actor.apply(actor_params, cat(obs, actions, goal)))
        return jnp.clip(actions + delta, -1.0, 1.0)

    def proposals(vae, actor_params, obs, goal, key, n):
        """n perturbed VAE proposals per state: obs (*B, Do) → obs, goal, actions with shape (*B, n, ·)."""
        obs = jnp.broadcast_to(obs[..., None, :], obs.shape[:-1] + (n, obs.shape[-1]))
        goal = jnp.broadcast_to(goal[..., None, :], goal.shape[:-1] + (n, goal.shape[-1]))
        return obs, goal, perturb(actor_params, obs, goal, decode(vae, obs, goal, key))

    def q_value(critic_params, obs, goal, actions):
        q = critic.apply(critic_params, cat(obs, actions, goal))[..., 0]
        if config.value_bounds is None:
            return q
        low, high = config.value_bounds
        return 0.5 * (high + low) + 0.5 * (high - low) * jnp.tanh(q)

    def q_values(critic_params, obs, goal, actions):
        """Q-values of the whole ensemble, (E, *B)."""
        return jax.vmap(q_value, in_axes=(0, None, None, None))(critic_params, obs, goal, actions)

    def first(critic_params):
        return jax.tree.map(lambda x: x[0], critic_params)

    def vae_loss(vae, obs, goal, actions, key):
        mean, logvar = jnp.split(encoder.apply(vae["encoder"], cat(actions, obs, goal)), 2, axis=-1)
        z = mean + jnp.exp(0.5 * logvar) * jax.random.normal(key, mean.shape)
        recons = jnp.tanh(decoder.apply(vae["decoder"], cat(z, obs, goal)))
        recons_loss = jnp.mean((recons - actions) ** 2)
        kl_loss = jnp.mean(jnp.sum(-0.5 * (1.0 + logvar - mean**2 - jnp.exp(logvar)), axis=-1))
        return recons_loss + config.kl_weight * kl_loss, (recons_loss, kl_loss)

    def q_target(state, vae, batch_n, key):
        obs, goal, acts = proposals(vae, state.actor_target, batch_n.next_obs, batch_n.goal, key,
                                    config.num_action_samples)
        q = q_values(state.critic_target, obs, goal, acts)  # (E, B, n)
        w = config.ensemble_weight
        value = (w * q.min(axis=0) + (1.0 - w) * q.max(axis=0)).max(axis=-1)
        return batch_n.rewards + (1.0 - batch_n.dones) * config.discount * value

    def critic_loss(critic_params, batch_n, target):
        q = q_values(critic_params, batch_n.obs, batch_n.goal, batch_n.actions)  # (E, B)
        per_critic = jnp.mean((q - target) ** 2, axis=-1)
        return per_critic.sum(), (per_critic, q)

    def actor_loss(actor_params, vae, critic_params, batch_n, key):
        sampled = decode(vae, batch_n.obs, batch_n.goal, key)
        acts = perturb(actor_params, batch_n.obs, batch_n.goal, sampled)
        return -jnp.mean(q_value(first(critic_params), batch_n.obs, batch_n.goal, acts))

    def normalised(norm, batch):
        return batch.replace(obs=norm.obs(batch.obs), next_obs=norm.obs(batch.next_obs),
                             goal=norm.goal(batch.goal))

    def metrics(vae_out, critic_out, target, a_loss):
        (v_loss, (recons, kl)), (c_sum, (per_critic, q)) = vae_out, critic_out
        out = {"loss": v_loss + c_sum + a_loss, "vae_loss": v_loss, "recons_loss": recons,
               "kl_loss": kl, "actor_loss": a_loss, "q_mean": q.mean(), "q_target_mean": target.mean()}
        out.update({f"critic{i + 1}_loss": per_critic[i] for i in range(config.critic_ensemble)})
        return out

    def init(key, spec: Spec) -> BCQState:
        k_enc, k_dec, k_critic, k_actor, k_state = jax.random.split(key, 5)
        obs, goal = jnp.zeros((1, spec.obs_dim)), jnp.zeros((1, spec.goal_dim))
        acts, z = jnp.zeros((1, action_dim)), jnp.zeros((1, config.latent_dim))
        vae = {"encoder": encoder.init(k_enc, cat(acts, obs, goal)),
               "decoder": decoder.init(k_dec, cat(z, obs, goal))}
        critics = jax.vmap(lambda k: critic.init(k, cat(obs, acts, goal)))(
            jax.random.split(k_critic, config.critic_ensemble))
        actor_params = actor.init(k_actor, cat(obs, acts, goal))
        return BCQState(vae, critics, critics, actor_params, actor_params, vae_opt.init(vae),
                        critic_opt.init(critics), actor_opt.init(actor_params), spec.norm, k_state,
                        jnp.zeros((), jnp.int32))

    def update(state: BCQState, batch):
        key, k_vae, k_target, k_actor = jax.random.split(state.key, 4)
        b = normalised(state.norm, batch)

        vae_out, grads = jax.value_and_grad(vae_loss, has_aux=True)(state.vae, b.obs, b.goal, b.actions, k_vae)
        updates, v_opt = vae_opt.update(grads, state.vae_opt, state.vae)
        vae = optax.apply_updates(state.vae, updates)

        target = jax.lax.stop_gradient(q_target(state, vae, b, k_target))
        critic_out, grads = jax.value_and_grad(critic_loss, has_aux=True)(state.critic, b, target)
        updates, c_opt = critic_opt.update(grads, state.critic_opt, state.critic)
        critics = optax.apply_updates(state.critic, updates)

        a_loss, grads = jax.value_and_grad(actor_loss)(state.actor, vae, critics, b, k_actor)
        updates, a_opt = actor_opt.update(grads, state.actor_opt, state.actor)
        actor_params = optax.apply_updates(state.actor, updates)

        polyak = lambda new, old: optax.incremental_update(new, old, config.target_tau)
        state = state.replace(
            vae=vae, critic=critics, actor=actor_params, vae_opt=v_opt, critic_opt=c_opt, actor_opt=a_opt,
            critic_target=polyak(critics, state.critic_target),
            actor_target=polyak(actor_params, state.actor_target), key=key, step=state.step + 1)
        return state, metrics(vae_out, critic_out, target, a_loss)

    def evaluate(state: BCQState, batch, key):
        k_vae, k_target, k_actor = jax.random.split(key, 3)
        b = normalised(state.norm, batch)
        vae_out = vae_loss(state.vae, b.obs, b.goal, b.actions, k_vae)
        target = q_target(state, state.vae, b, k_target)
        critic_out = critic_loss(state.critic, b, target)
        a_loss = actor_loss(state.actor, state.vae, state.critic, b, k_actor)
        return metrics(vae_out, critic_out, target, a_loss)

    def sample(key, data, rows):
        return sample_transitions(key, data, rows, config.batch_size)

    def policy(state: BCQState):
        return {"vae": state.vae, "actor": state.actor, "critic": first(state.critic), "norm": state.norm}

    def initial_carry(batch_shape=()):
        return ()

    def act(params, obs, goal, carry, key):
        norm = params["norm"]
        o, g, acts = proposals(params["vae"], params["actor"], norm.obs(obs), norm.goal(goal), key,
                               config.num_action_samples_act)
        q = q_value(params["critic"], o, g, acts)  # (*B, n)
        best = jnp.argmax(q, axis=-1)[..., None, None]
        return jnp.take_along_axis(acts, best, axis=-2)[..., 0, :], carry

    return Learner(config.name, init, update, evaluate, sample, policy, act, initial_carry)
