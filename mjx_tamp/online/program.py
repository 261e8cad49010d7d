"""A training round as one jitted program: an episode in every environment, with the updates between steps.

`round(runner, learning)` for one seed:
1. every environment starts from a push instance drawn uniformly (with replacement) from the file,
2. `horizon` control steps, each: features of the observations (learners.tqc `observe`), a sampled
   action (uniform random while not `learning`), one vectorized env step, the contact kinds of every
   env (collisions.py), then — when `learning` — `updates_per_step` TQC updates on HER minibatches
   of earlier rounds' episodes,
3. the round's episodes go into the HER buffer as one block.
`programs` jits the vmap of it over seeds, split over devices (learners.sharding; runners donated),
so the host loop only saves and logs.

The env is any object with pure `reset(instance) -> state` and `step(state, action) -> state` whose
state has `.task` (mjx_tamp.env.state.TaskState); `contacts(state) -> (K,) bool` tells which of the
contact kinds `contacts.kinds` (names, collisions.py) the state has.
Reward and relabeled goals are the task's: sparse reward (0 within 5 cm of the goal, else −1), the
achieved goal is the object position `obs[7:10]`.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

import jax
import jax.numpy as jnp
from flax import struct

from learners import her
from learners.her import EpisodeBuffer
from learners.sharding import DataParallel, data_parallel
from learners.tqc import FEATURE_DIM, GOAL_DIM, TQC, TQCState, make as make_tqc
from learners.train import seed_keys
from mjx_tamp.env import task
from mjx_tamp.online.config import OnlineConfig


@struct.dataclass
class Runner:
    """One seed's training carry between rounds (all envs start afresh each round)."""

    learner: TQCState
    buffer: EpisodeBuffer
    key: jnp.ndarray


def achieved_goal(obs):
    """The goal an observation (or feature vector) reaches: p_base_obj [m]."""
    return obs[..., 7:10]


def sparse_reward(next_obs, goal):
    return task.sparse_reward(jnp, next_obs, goal)


def make_init(config: OnlineConfig, tqc: TQC):
    """init(key) -> Runner of one seed, with an empty buffer."""
    capacity = her.capacity_episodes(config.her, config.horizon, config.envs)

    def init(key):
        k_learner, k_loop = jax.random.split(key)
        buffer = her.init_buffer(capacity, config.horizon, FEATURE_DIM, task.ACTION_DIM, GOAL_DIM)
        return Runner(tqc.init(k_learner), buffer, k_loop)

    return init


def make_round(config: OnlineConfig, env, contacts: Callable, instances, tqc: TQC):
    """round(runner, learning) -> (runner, metrics) for one seed; metrics are scalars (see `_summary`)."""
    sample = her.make_sampler(config.her, config.tqc.batch_size, achieved_goal, sparse_reward)
    n_instances = jax.tree.leaves(instances)[0].shape[0]
    n = config.envs

    def train(learner, buffer, key):
        def one(learner, k):
            return tqc.update(learner, sample(k, buffer))

        learner, metrics = jax.lax.scan(one, learner, jax.random.split(key, config.updates_per_step))
        return learner, jax.tree.map(jnp.mean, metrics)

    def skip(learner, buffer, key):
        shapes = jax.eval_shape(train, learner, buffer, key)[1]
        return learner, jax.tree.map(lambda s: jnp.zeros(s.shape, s.dtype), shapes)

    def round_(runner: Runner, learning):
        key, k_start, k_steps = jax.random.split(runner.key, 3)
        picked = jax.random.randint(k_start, (n,), 0, n_instances)
        states = jax.vmap(env.reset)(jax.tree.map(lambda x: x[picked], instances))
        goal = states.task.goal

        def step(carry, key):
            states, memory, learner = carry
            k_act, k_random, k_update = jax.random.split(key, 3)
            features, memory = tqc.observe(states.task.obs, memory)
            actions = jnp.where(learning, tqc.explore(tqc.policy(learner), features, goal, k_act),
                                jax.random.uniform(k_random, (n, task.ACTION_DIM), minval=-1.0, maxval=1.0))
            states = jax.vmap(env.step)(states, actions)
            hits = jax.vmap(contacts)(states)
            if config.updates_per_step:
                learner, metrics = jax.lax.cond(learning, train, skip, learner, runner.buffer, k_update)
            else:
                metrics = {}
            outputs = (features, actions, hits, states.task.success & ~states.task.failed, metrics)
            return (states, memory, learner), outputs

        init = (states, tqc.initial_carry((n,)), runner.learner)
        (states, memory, learner), (features, actions, hits, success, metrics) = jax.lax.scan(
            step, init, jax.random.split(k_steps, config.horizon))
        last, _ = tqc.observe(states.task.obs, memory)
        episodes_obs = jnp.swapaxes(jnp.concatenate([features, last[None]]), 0, 1)  # (N, T + 1, D)
        buffer = her.add(runner.buffer, episodes_obs, jnp.swapaxes(actions, 0, 1), goal)
        updates = jnp.where(learning, config.updates_per_step * config.horizon, 0)
        summary = _summary(states, contacts.kinds, hits, success, metrics, updates)
        return Runner(learner, buffer, key), summary

    return round_


def _summary(states, kinds, hits, success, metrics, updates) -> dict[str, Any]:
    """Per-round scalars: episode outcomes (rates over envs), contact counts (control steps with a
    contact of the kind, and episodes with at least one), gradient steps and mean update metrics."""
    task_state = states.task
    distance = task.object_goal_distance(jnp, task_state.obs, task_state.goal)
    out = {
        "success_rate": jnp.mean(jnp.any(success, axis=0)),
        "final_success_rate": jnp.mean(task_state.success & ~task_state.failed),
        "final_distance_m": jnp.mean(distance),
        "fallen": jnp.sum(task_state.fallen),
        "failed": jnp.sum(task_state.failed),
        "updates": updates,
    }
    for i, kind in enumerate(kinds):
        out[f"{kind}_steps"] = jnp.sum(hits[..., i])
        out[f"{kind}_episodes"] = jnp.sum(jnp.any(hits[..., i], axis=0))
    out.update({k: jnp.mean(v) for k, v in metrics.items()})
    return out


@dataclasses.dataclass(frozen=True)
class Programs:
    """Compiled programs of a run: all seeds at once (leading axis of every Runner leaf).

    - init(keys) -> Runner
    - round(runners, learning) -> (runners, metrics)   seeds split over the devices of `parallel`;
      donates `runners` (pass `parallel.shard(init_runners(...))`); metrics leaves (S,)
    """

    tqc: TQC
    init: Callable[..., Runner]
    round: Callable[..., Any]
    parallel: DataParallel

    def init_runners(self, config: OnlineConfig) -> Runner:
        return self.init(seed_keys(config))


def programs(config: OnlineConfig, env, contacts: Callable, instances, parallel: DataParallel | None = None) -> Programs:
    """The programs of `config` on the devices of `parallel` (default: the first device)."""
    parallel = parallel or data_parallel(1)
    tqc = make_tqc(config.tqc, task.ACTION_DIM)
    round_ = parallel.map(make_round(config, env, contacts, instances, tqc), in_axes=(0, None))
    return Programs(tqc, jax.jit(jax.vmap(make_init(config, tqc))), jax.jit(round_, donate_argnums=0), parallel)
