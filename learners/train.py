"""Jittable training programs: one epoch is one `lax.scan` of gradient steps; seeds are `vmap`ped.

The dataset arrays are an argument shared by all seeds (`in_axes=None`), never copied per seed.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any, Callable

import jax
import jax.numpy as jnp
from flax import struct

from learners import registry
from learners.config import TrainConfig
from learners.dataset import Data, Dataset
from learners.learner import Learner, Spec
from learners.sharding import DataParallel, data_parallel


@struct.dataclass
class Runner:
    """One seed's training carry: the learner state and the key stream for minibatches."""

    state: Any
    key: jnp.ndarray


def seed_keys(config: TrainConfig) -> jnp.ndarray:
    """(seeds, 2) keys; seed i's key does not depend on how many seeds run beside it."""
    base = jax.random.PRNGKey(config.seed)
    return jax.vmap(lambda i: jax.random.fold_in(base, i))(jnp.arange(config.seeds))


def spec_of(dataset: Dataset) -> Spec:
    return Spec(dataset.norm, dataset.obs_dim, dataset.goal_dim)


def make_init(learner: Learner):
    """init(key, spec) -> Runner for one seed."""
    def init(key, spec: Spec):
        k_state, k_data = jax.random.split(key)
        return Runner(learner.init(k_state, spec), k_data)

    return init


def make_epoch(learner: Learner, steps_per_epoch: int, valid_batches: int):
    """epoch(runner, data) -> (runner, metrics) for one seed.

    metrics maps "train/<name>" to the mean over the epoch's gradient steps and "valid/<name>" to
    the mean over `valid_batches` minibatches of the validation split, evaluated after the steps.
    """
    def step(runner: Runner, data: Data):
        key, k_batch = jax.random.split(runner.key)
        state, metrics = learner.update(runner.state, learner.sample(k_batch, data, data.train_idx))
        return Runner(state, key), metrics

    def validate(state, data: Data, key):
        def one(k):
            k_batch, k_eval = jax.random.split(k)
            return learner.evaluate(state, learner.sample(k_batch, data, data.valid_idx), k_eval)

        return jax.lax.map(one, jax.random.split(key, valid_batches))  # one batch in memory at a time

    def epoch(runner: Runner, data: Data):
        runner, train = jax.lax.scan(lambda r, _: step(r, data), runner, None, steps_per_epoch)
        key, k_valid = jax.random.split(runner.key)
        valid = validate(runner.state, data, k_valid)
        metrics = {f"train/{k}": v.mean() for k, v in train.items()}
        metrics.update({f"valid/{k}": v.mean() for k, v in valid.items()})
        return Runner(runner.state, key), metrics

    return epoch


def make_train(config: TrainConfig, dataset: Dataset):
    """train(keys, data) -> (runners, metrics): all epochs of all seeds in one jittable program.

    keys (S, 2) are per-seed keys (see `seed_keys`); metrics leaves have shape (epochs, S).
    """
    learner = registry.make_learner(config.algo, dataset.action_dim)
    init = jax.vmap(make_init(learner), in_axes=(0, None))
    epoch = jax.vmap(make_epoch(learner, config.steps_per_epoch, config.valid_batches), in_axes=(0, None))
    spec = spec_of(dataset)

    def train(keys, data: Data):
        return jax.lax.scan(lambda r, _: epoch(r, data), init(keys, spec), None, config.epochs)

    return train


@dataclasses.dataclass(frozen=True)
class Programs:
    """Compiled pieces of the host training loop.

    - init(key, spec) -> Runner                     one seed (compiled once for any number of seeds)
    - epoch(runners, data) -> (runners, metrics)    all seeds, vmapped and split over the devices of
      `parallel`; donates `runners`. Pass it runners and data placed as `start` places them: as it
      returns them, so both stay in place between epochs and it compiles once (padding seeds repeat
      the last). Runners placed otherwise make `jit` compile it again on the second call.
    """

    learner: Learner
    init: Callable[..., Runner]
    epoch: Callable[..., Any]
    parallel: DataParallel

    def init_runners(self, keys: jnp.ndarray, spec: Spec) -> Runner:
        """Runners of all seeds stacked on a leading axis."""
        return jax.tree.map(lambda *xs: jnp.stack(xs), *[self.init(k, spec) for k in keys])

    def start(self, keys: jnp.ndarray, spec: Spec, data: Data) -> tuple[Runner, Data]:
        """Runners of all seeds split over the devices, and `data` on every device: what `epoch` takes."""
        return self.parallel.shard(self.init_runners(keys, spec)), self.parallel.replicate(data)


def programs(config: TrainConfig, action_dim: int, parallel: DataParallel | None = None) -> Programs:
    """Jitted programs for `config` on the devices of `parallel` (default: the first device), shared by
    every run of an equal configuration in this process."""
    factory = registry.ALGORITHMS[config.algo.name][1]
    return _programs(factory, config.algo, config.steps_per_epoch, config.valid_batches, action_dim,
                     parallel or data_parallel(1))


@functools.lru_cache(maxsize=16)
def _programs(factory, algo, steps_per_epoch: int, valid_batches: int, action_dim: int,
              parallel: DataParallel) -> Programs:
    learner = factory(algo, action_dim)
    epoch = parallel.map(make_epoch(learner, steps_per_epoch, valid_batches), in_axes=(0, None))
    return Programs(learner, jax.jit(make_init(learner)), jax.jit(epoch, donate_argnums=0), parallel)
